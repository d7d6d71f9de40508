#!/usr/bin/env python3
"""The repository stands alone: no code, script, config or doc names a path outside it.

Fails (exit 1, each finding as FILE:LINE: why) when a tracked text file
  - names the old shared folder or its notes (../shared, MIRAGE_SHARED_DIR, the design,
    algorithm, anchor and container notes that used to live beside the checkout), or an
    absolute path of a development machine (/work/...);
  - links (markdown [..](target) or a backticked `../path`) to a relative path that leaves the
    repository or does not exist.
Usage: self_contained_test.py REPOSITORY_ROOT
"""
import os
import re
import subprocess
import sys

ROOT = os.path.realpath(sys.argv[1] if len(sys.argv) > 1 else ".")
SELF = os.path.relpath(os.path.realpath(__file__), ROOT)
SKIP_DIRS = {".git", "build", "out", "results", "__pycache__"}
FORBIDDEN = [
    (re.compile(r"\.\./shared\b"), "names ../shared, a folder outside the repository"),
    (re.compile(r"\bMIRAGE_SHARED_DIR\b"), "uses MIRAGE_SHARED_DIR (the BARN data are data/barn)"),
    (re.compile(r"(?<![\w/])(?:ALGORITHMS|DESIGN|ANCHORS|CONTAINERS)\.md\b"),
     "cites a note that is not in the repository"),
    (re.compile(r"(?<![\w.])/work/\w"), "names an absolute path of a development machine"),
]
MD_LINK = re.compile(r"\]\(([^)\s]+)\)")
TICKED = re.compile(r"`(\.\./[^`\s]+)`")


def tracked_files():
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], check=True,
                             capture_output=True).stdout
        return [f for f in out.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for top, dirs, names in os.walk(ROOT):
            dirs[:] = [d for d in dirs if d not in SKIP_DIRS]
            files += [os.path.relpath(os.path.join(top, n), ROOT) for n in names]
        return files


def text(path):
    with open(path, "rb") as f:
        data = f.read()
    if b"\0" in data[:8192]:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def inside(path):
    real = os.path.realpath(path)
    return real == ROOT or real.startswith(ROOT + os.sep)


def main():
    findings = []
    files = tracked_files()
    for rel in files:
        if rel == SELF or rel.startswith("data/") or rel == "LICENSE":
            continue
        full = os.path.join(ROOT, rel)
        body = text(full) if os.path.isfile(full) else None
        if body is None:
            continue
        for n, line in enumerate(body.splitlines(), 1):
            for pattern, why in FORBIDDEN:
                if pattern.search(line):
                    findings.append(f"{rel}:{n}: {why}: {line.strip()[:100]}")
            if not rel.endswith(".md"):
                continue
            targets = [m.group(1) for m in MD_LINK.finditer(line)]
            targets += [m.group(1) for m in TICKED.finditer(line)]
            for target in targets:
                if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                    continue
                path = target.split("#")[0]
                resolved = os.path.join(os.path.dirname(full), path)
                if not inside(resolved):
                    findings.append(f"{rel}:{n}: links outside the repository: {target}")
                elif not os.path.exists(resolved) and not os.path.exists(os.path.join(ROOT, path)):
                    findings.append(f"{rel}:{n}: links to a missing file: {target}")
    if len(files) < 100:
        findings.append(f"only {len(files)} files found under {ROOT}: not the repository?")
    for f in findings:
        print(f)
    print(f"{len(files)} files checked, {len(findings)} findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
