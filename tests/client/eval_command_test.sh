#!/usr/bin/env bash
# End-to-end test of `mirage eval`: DWA on two BARN worlds with one seed, the files it writes,
# and the errors a user gets for bad options. Usage: eval_command_test.sh path/to/mirage
set -euo pipefail
MIRAGE="$1"
HERE="$(cd "$(dirname "$0")" && pwd)"
BARN="${MIRAGE_BARN_DIR:-$HERE/../../data/barn}"
WORLDS="$BARN/worlds"
[ -d "$WORLDS" ] || { echo "FAIL: no BARN worlds at $WORLDS (set MIRAGE_BARN_DIR)" >&2; exit 1; }
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_fail() {  # expect_fail "what" "needle in stderr" cmd...
  local what="$1" needle="$2"; shift 2
  if "$@" >"$WORK/out" 2>"$WORK/err"; then fail "$what: succeeded"; fi
  grep -qF -- "$needle" "$WORK/err" || { cat "$WORK/err" >&2; fail "$what: no '$needle' in stderr"; }
  echo "ok: $what"
}

"$MIRAGE" eval --help | grep >/dev/null -- "--world-list" || fail "eval --help lists no --world-list"

"$MIRAGE" eval --policy dwa --worlds "$WORLDS" --world-list 1,2 --seeds 1 --threads 2 \
  --out "$WORK/results" >"$WORK/table.txt" 2>"$WORK/progress.txt"
cat "$WORK/table.txt"
D="$WORK/results/dwa"
for f in runs.csv summary.json trajectories/world_001_seed_1.csv trajectories/world_002_seed_1.csv \
         pictures/world_001.png pictures/world_002.png; do
  [ -s "$D/$f" ] || fail "missing or empty $f"
done
head -1 "$D/runs.csv" | grep >/dev/null "^world,seed,success,collision,timeout,time,score,score_4_8," \
  || fail "runs.csv header: $(head -1 "$D/runs.csv")"
[ "$(tail -n +2 "$D/runs.csv" | wc -l)" -eq 2 ] || fail "runs.csv should have 2 rows"
tail -n +2 "$D/runs.csv" | cut -d, -f1,2 | tr '\n' ' ' | grep >/dev/null "^1,1 2,1 $" \
  || fail "runs.csv rows are not worlds 1 and 2, seed 1"
[ "$(head -1 "$D/trajectories/world_001_seed_1.csv")" = "t,x,y,yaw" ] || fail "trajectory header"
/usr/bin/python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
assert s["policy"] == "dwa", s["policy"]
assert s["runs"] == 2 and s["worlds"] == [1, 2] and s["seeds"] == 1, s
assert 0 <= s["success_rate"] <= 1 and s["mirage_version"], s
assert "eval" in s["command_line"] and s["wall_time_s"] > 0, s
' "$D/summary.json" || fail "summary.json"
head -c 8 "$D/pictures/world_001.png" | od -An -tx1 | grep >/dev/null "89 50 4e 47 0d 0a 1a 0a" \
  || fail "world_001.png is not a PNG"
grep -q "^dwa " "$WORK/table.txt" || fail "no table row for dwa"
grep -q "2/2 runs" "$WORK/progress.txt" || fail "no progress on stderr"
ls -R "$WORK/results" | grep >/dev/null "\.tmp\." && fail "temporary files left behind"
echo "ok: eval dwa on worlds 1,2"

# --quiet prints no progress; --no-pictures draws none.
"$MIRAGE" eval --policy dwa --worlds "$WORLDS" --world-list 1 --out "$WORK/q" --quiet \
  --no-pictures >/dev/null 2>"$WORK/quiet.txt"
[ ! -s "$WORK/quiet.txt" ] || fail "--quiet printed: $(cat "$WORK/quiet.txt")"
[ ! -e "$WORK/q/dwa/pictures" ] || fail "--no-pictures drew pictures"
echo "ok: --quiet and --no-pictures"

# The physics simulator (--sim physics, the MuJoCo Jackal): every shipped planner and DWA on two
# worlds each, the same trajectory bytes with one thread and with two, summary.json saying
# which sim, and the learned planners reaching both goals.
M="$HERE/../../models"
for threads in 1 2; do
  "$MIRAGE" eval --policy dwa "$M/lfh-0.4.model" "$M/lfh-1.0.model" "$M/hlsd-0.4.model" \
    "$M/hlsd-1.0.model" --sim physics --worlds "$WORLDS" --world-list 1,2 --threads "$threads" \
    --out "$WORK/phys$threads" --quiet --no-pictures >"$WORK/phys$threads.txt"
done
cat "$WORK/phys2.txt"
for p in lfh-0.4 lfh-1.0 hlsd-0.4 hlsd-1.0; do
  grep -q "^$p  *2  *1.000 " "$WORK/phys1.txt" || fail "physics $p: not 2 of 2: $(cat "$WORK/phys1.txt")"
done
for p in dwa lfh-0.4 lfh-1.0 hlsd-0.4 hlsd-1.0; do
  [ "$(tail -n +2 "$WORK/phys1/$p/runs.csv" | wc -l)" -eq 2 ] || fail "physics $p: not 2 runs"
  for w in 001 002; do
    cmp -s "$WORK/phys1/$p/trajectories/world_${w}_seed_1.csv" \
      "$WORK/phys2/$p/trajectories/world_${w}_seed_1.csv" ||
      fail "physics $p world $w: the trajectory differs between 1 and 2 threads"
  done
  /usr/bin/python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
assert s["sim"] == "physics" and s["runs"] == 2, s
' "$WORK/phys1/$p/summary.json" || fail "physics $p summary.json"
done
cmp -s "$WORK/phys1/dwa/trajectories/world_001_seed_1.csv" "$D/trajectories/world_001_seed_1.csv" &&
  fail "the physics run drove exactly as the kinematic one"
echo "ok: --sim physics, the same bytes whatever the thread count"
expect_fail "unknown sim" "--sim" \
  "$MIRAGE" eval --policy dwa --worlds "$WORLDS" --world-list 1 --sim gazebo --out "$WORK/never"

# The collision outline (--outline): it only judges contact, so a bigger outline's run is the
# same drive cut off no later: fenders' trajectory a prefix of jackal's, jackal's of chassis'.
for o in chassis jackal fenders; do
  "$MIRAGE" eval --policy dwa --worlds "$WORLDS" --world-list 1,2 --outline "$o" --quiet \
    --no-pictures --out "$WORK/outline_$o" >/dev/null
  /usr/bin/python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
assert s["sim"] == "kinematic" and s["outline"] == sys.argv[2], s
' "$WORK/outline_$o/dwa/summary.json" "$o" || fail "outline $o summary.json"
done
for w in 001 002; do
  for pair in "fenders jackal" "jackal chassis"; do
    set -- $pair
    small="$WORK/outline_$2/dwa/trajectories/world_${w}_seed_1.csv"
    big="$WORK/outline_$1/dwa/trajectories/world_${w}_seed_1.csv"
    [ "$(head -c "$(stat -c %s "$big")" "$small")" = "$(cat "$big")" ] ||
      fail "world $w: the $1 run is not a prefix of the $2 run"
  done
done
echo "ok: --outline chassis|jackal|fenders"
expect_fail "chassis outline in physics" "chassis" \
  "$MIRAGE" eval --policy dwa --worlds "$WORLDS" --world-list 1 --sim physics --outline chassis \
  --out "$WORK/never"

expect_fail "held-back world" "world 3 is not in" \
  "$MIRAGE" eval --policy dwa --worlds "$WORLDS" --world-list 3 --out "$WORK/never"
expect_fail "bad world list" "'x' is not an index" \
  "$MIRAGE" eval --policy dwa --worlds "$WORLDS" --world-list 1,x --out "$WORK/never"
expect_fail "missing model" "no such model file" \
  "$MIRAGE" eval --policy "$WORK/none.model" --worlds "$WORLDS" --world-list 1 --out "$WORK/never"
expect_fail "missing worlds" "not found" \
  "$MIRAGE" eval --policy dwa --worlds "$WORK/nowhere" --out "$WORK/never"
[ ! -e "$WORK/never" ] || fail "a failed eval wrote output"
echo "PASS"
