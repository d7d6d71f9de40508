#!/usr/bin/env bash
# Reproduces RESULTS.md's remote-planning table: lfh-1.0, hlsd-1.0 and DWA on the 200 BARN
# worlds of data/barn (1 seed, kinematic simulator) with a simulated link between the robot and
# its planner - one-way delay 0, 10, 25, 50, 100 and 200 ms, jitter 20 % of the delay (normal),
# 1 % of messages lost each way and sent again after 200 ms, in order (gRPC over TCP) - through
# the old link (sync: an answer within 40 ms or a stop) and the new one (predictive: pipelined
# requests planned for when they apply, command horizons, the robot's own check). Writes
# results/link/<mode>-<delay>ms/<policy>/runs.csv, results/link/summary.csv and
# results/link/table.md, and draws results/link/link.png when the mirage CLI has `plot`.
# About 50 minutes on 2 cores.
# Usage: scripts/link_results.sh [output dir, default results/link]
#   MODES="predictive" runs one link only, RUN_DELAYS="50 100" some delays only (the table needs
#   every mode and delay: the others' runs from before, in the same output dir)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-results/link}"

# The mirage CLI: MIRAGE_BIN=path/to/mirage reuses a build, else the release preset's.
source scripts/mirage_cli.sh
mkdir -p "$OUT"

start=$(date +%s)
PLANNERS=(models/lfh-1.0.model models/hlsd-1.0.model dwa)
DELAYS=(0 10 25 50 100 200)
for mode in ${MODES:-sync predictive}; do
  for d in ${RUN_DELAYS:-${DELAYS[*]}}; do
    jitter=$(awk "BEGIN { print $d * 0.2 }")
    "$MIRAGE" eval --no-pictures -q -o "$OUT/$mode-${d}ms" -p "${PLANNERS[@]}" \
      --link-mode "$mode" --link-delay-ms "$d" --link-jitter-ms "$jitter" --link-loss 0.01 \
      --link-stream > "$OUT/$mode-${d}ms.txt"
    echo "$mode ${d} ms: done ($(( $(date +%s) - start )) s)"
  done
done
echo "evaluation took $(( $(date +%s) - start )) s"

python3 - "$OUT" "${DELAYS[*]}" <<'PY'
import csv, os, sys
out, delays = sys.argv[1], [int(d) for d in sys.argv[2].split()]
policies = [("lfh-1.0", "LfH, D_1.0"), ("hlsd-1.0", "HLSD, D_1.0, sober"), ("dwa", "DWA")]
modes = [("sync", "old link (sync)"), ("predictive", "new link (predictive)")]

def stats(path):
    runs = list(csv.DictReader(open(path)))
    n = len(runs)
    return {"n": n,
            "success": sum(r["success"] == "1" for r in runs) / n,
            "collision": sum(r["collision"] == "1" for r in runs) / n,
            "score": sum(float(r["score"]) for r in runs) / n,
            "stops": sum(int(r["horizon_stops"]) for r in runs) / max(1, sum(int(r["cycles"]) for r in runs)),
            "rtt": sorted(float(r["rtt_p50_ms"]) for r in runs)[n // 2]}

table = {}
with open(os.path.join(out, "summary.csv"), "w") as f:
    f.write("policy,mode,delay_ms,runs,success,collision,score,rtt_p50_ms\n")
    for p, _ in policies:
        for m, _ in modes:
            for d in delays:
                s = stats(os.path.join(out, f"{m}-{d}ms", p, "runs.csv"))
                table[(p, m, d)] = s
                f.write(f"{p},{m},{d},{s['n']},{s['success']:.4f},{s['collision']:.4f},"
                        f"{s['score']:.4f},{s['rtt']:.1f}\n")

lines = ["| planner | link | " + " | ".join(f"{d} ms" for d in delays) + " |",
         "|---|---|" + "---|" * len(delays)]
for p, pname in policies:
    for m, mname in modes:
        cells = []
        for d in delays:
            s = table[(p, m, d)]
            cells.append(f"{s['success']:.3f} / {s['collision']:.3f} / {s['score']:.4f}")
        lines.append(f"| {pname} | {mname} | " + " | ".join(cells) + " |")
lines.append("")
lines.append("Cells: success / collision / 2-8 score over the runs; one-way delay in the header "
             "(jitter 20 %, 1 % loss each way, retransmitted after 200 ms).")
lines.append("")
lines.append("Targets (new link): at 50 ms success >= 0.98 and score >= 90 % of the planner's at "
             "0 ms; at 200 ms collisions no higher than at 0 ms.")
for p, pname in policies:
    z, f, t = (table[(p, "predictive", d)] for d in (0, 50, 200))
    lines.append(f"- {pname}: 50 ms success {f['success']:.3f}, score {f['score']:.4f} = "
                 f"{100 * f['score'] / z['score'] if z['score'] else float('nan'):.1f} % of 0 ms; "
                 f"200 ms collisions {t['collision']:.3f} (0 ms: {z['collision']:.3f})")
open(os.path.join(out, "table.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
if "$MIRAGE" plot --help >/dev/null 2>&1; then
  "$MIRAGE" plot --csv "$OUT/summary.csv" --x delay_ms --y success,score --series policy,mode \
    --title "BARN over a link: 200 worlds, jitter 20 %, 1 % loss" --x-label "one-way delay (ms)" \
    -o "$OUT/link.png"
fi
