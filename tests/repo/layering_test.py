#!/usr/bin/env python3
"""The layers keep their shape (docs/architecture.md): fails when

  - core/ includes proto/, server/, client/, robot_bridge/, logging/, generated protobuf or gRPC
    code (core has no transport and no service schemas);
  - proto/ or logging/ include server/, client/ or robot_bridge/ (they sit below all three);
  - client/ includes server/ or robot_bridge/; server/ includes client/ or robot_bridge/;
    robot_bridge/ includes server/, client/commands/ or client/render/ (each talks to the
    others only through the libraries below them; the robot's binary draws no pictures).
Usage: layering_test.py REPOSITORY_ROOT
"""
import os
import re
import sys

ROOT = os.path.realpath(sys.argv[1] if len(sys.argv) > 1 else ".")
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
GENERATED = re.compile(r"\.pb\.h$|^grpc\+\+/|^grpcpp/|^grpc/|^google/protobuf/")
RULES = {
    "core": (("proto/", "server/", "client/", "robot_bridge/", "logging/"), True),
    "proto": (("server/", "client/", "robot_bridge/"), False),
    "logging": (("server/", "client/", "robot_bridge/", "proto/"), True),
    "client": (("server/", "robot_bridge/"), False),
    "server": (("client/", "robot_bridge/"), False),
    # The robot's binary draws no pictures (no Cairo): not client/render/ either.
    "robot_bridge": (("server/", "client/commands/", "client/render/"), False),
}


def main():
    findings = []
    checked = 0
    for layer, (banned, no_generated) in RULES.items():
        for top, _, names in os.walk(os.path.join(ROOT, layer)):
            for name in names:
                if not name.endswith((".h", ".cc")):
                    continue
                path = os.path.join(top, name)
                rel = os.path.relpath(path, ROOT)
                checked += 1
                with open(path, encoding="utf-8") as f:
                    for n, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        inc = m.group(1)
                        if inc.startswith(banned):
                            findings.append(f"{rel}:{n}: {layer}/ includes {inc}")
                        elif no_generated and GENERATED.search(inc):
                            findings.append(f"{rel}:{n}: {layer}/ includes generated or gRPC code {inc}")
    if checked < 100:
        findings.append(f"only {checked} sources under {ROOT}: not the repository?")
    for f in findings:
        print(f)
    print(f"{checked} sources checked, {len(findings)} findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
