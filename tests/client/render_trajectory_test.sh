#!/usr/bin/env bash
# `mirage render --trajectory`: a run's picture from its trajectory file (the t,x,y,yaw CSV that
# mirage-bridge --trajectory and mirage eval write) on its BARN world, the outcome judged by the
# BARN rules; bad input refused with exit 2, the file named, and no picture written.
# Usage: render_trajectory_test.sh path/to/mirage BARN_DIR
set -euo pipefail
MIRAGE="$1"
BARN="$2"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
export MIRAGE_BARN_DIR="$BARN"
is_png() { head -c 8 "$1" | od -An -tx1 | grep "89 50 4e 47 0d 0a 1a 0a" >/dev/null; }
expect_exit2() {  # expect_exit2 "what" "needle in stderr" OUT cmd...
  local what="$1" needle="$2" out="$3" status=0; shift 3
  "$@" >"$WORK/out" 2>"$WORK/err" || status=$?
  [ "$status" -eq 2 ] || fail "$what: exit $status, not 2 ($(cat "$WORK/err"))"
  grep -qF -- "$needle" "$WORK/err" || fail "$what: no '$needle' in: $(cat "$WORK/err")"
  [ ! -e "$out" ] || fail "$what: $out was written"
  echo "ok: $what"
}

# World 1 starts at (-2.25, 3) facing +y. A short drive along +y (no event: unfinished), and a
# longer one straight on into the cylinders near y = 9 (a collision).
awk 'BEGIN { print "t,x,y,yaw"; for (k = 0; k <= 40; ++k) printf "%.4f,-2.25,%.4f,1.57\n", k * 0.05, 3 + k * 0.025 }' \
  >"$WORK/short.csv"
awk 'BEGIN { print "t,x,y,yaw"; for (k = 0; k <= 400; ++k) printf "%.4f,-2.0,%.4f,1.5708\n", k * 0.05, 3 + k * 0.025 }' \
  >"$WORK/crash.csv"

"$MIRAGE" render --trajectory "$WORK/short.csv" --world 1 -o "$WORK/short.png" >"$WORK/short.txt" ||
  fail "short: exit $?"
is_png "$WORK/short.png" || fail "short: not a PNG"
[ "$(wc -c <"$WORK/short.png")" -gt 10000 ] || fail "short: PNG too small"
grep -q "wrote $WORK/short.png (world_001.txt: unfinished" "$WORK/short.txt" ||
  fail "short: $(cat "$WORK/short.txt")"
echo "ok: a short trajectory drawn (PNG)"

"$MIRAGE" render --trajectory "$WORK/crash.csv" --world "$BARN/worlds/world_001.txt" \
  --title "world 1, straight on" --label straight --outline fenders -o "$WORK/crash.svg" \
  >"$WORK/crash.txt" || fail "crash: exit $?"
grep -q "collided" "$WORK/crash.txt" || fail "crash: $(cat "$WORK/crash.txt")"
grep -q "<svg" "$WORK/crash.svg" || fail "crash: not an SVG"
echo "ok: a collision drawn (SVG, world by path, title, label, outline)"

mkdir "$WORK/worlds"
cp "$BARN/worlds/world_001.txt" "$WORK/worlds/"
"$MIRAGE" render --trajectory "$WORK/short.csv" --world 1 --worlds "$WORK/worlds" \
  --walls "$BARN/containment_walls.txt" -o "$WORK/own.png" >/dev/null || fail "--worlds: exit $?"
is_png "$WORK/own.png" || fail "--worlds: not a PNG"
echo "ok: --worlds DIR and --walls"

# Bad input: exit 2, the file (and line) named, no picture; an older picture stays as it was.
printf 't,x,y,yaw\n0,-2.25,3,1.57\n0.05,-2.25,3\n' >"$WORK/bad.csv"
expect_exit2 "a row with 3 fields" "bad.csv:3: expected 4 fields" "$WORK/never.png" \
  "$MIRAGE" render --trajectory "$WORK/bad.csv" --world 1 -o "$WORK/never.png"
printf 'time,x,y\n0,1,2\n' >"$WORK/header.csv"
expect_exit2 "a foreign header" "header.csv:1: expected the header" "$WORK/never.png" \
  "$MIRAGE" render --trajectory "$WORK/header.csv" --world 1 -o "$WORK/never.png"
: >"$WORK/empty.csv"
expect_exit2 "an empty file" "empty trajectory" "$WORK/never.png" \
  "$MIRAGE" render --trajectory "$WORK/empty.csv" --world 1 -o "$WORK/never.png"
expect_exit2 "a missing trajectory" "nope.csv" "$WORK/never.png" \
  "$MIRAGE" render --trajectory "$WORK/nope.csv" --world 1 -o "$WORK/never.png"
expect_exit2 "no --world" "--trajectory needs --world" "$WORK/never.png" \
  "$MIRAGE" render --trajectory "$WORK/short.csv" -o "$WORK/never.png"
expect_exit2 "a missing world" "world_9999" "$WORK/never.png" \
  "$MIRAGE" render --trajectory "$WORK/short.csv" --world 9999 -o "$WORK/never.png"
expect_exit2 "neither --run nor --trajectory" "give --run FILE" "$WORK/never.png" \
  "$MIRAGE" render -o "$WORK/never.png"
cp "$WORK/short.png" "$WORK/kept.png"
expect_exit2 "an unknown picture format" ".png or .svg" "$WORK/never.gif" \
  "$MIRAGE" render --trajectory "$WORK/short.csv" --world 1 -o "$WORK/never.gif"
status=0
"$MIRAGE" render --trajectory "$WORK/bad.csv" --world 1 -o "$WORK/kept.png" 2>/dev/null || status=$?
[ "$status" -eq 2 ] && cmp -s "$WORK/short.png" "$WORK/kept.png" ||
  fail "a bad trajectory touched an existing picture (exit $status)"
echo "ok: an existing picture is left as it was"
if "$MIRAGE" render --trajectory "$WORK/short.csv" --world 1 --sample 3 -o "$WORK/never.png" \
  2>"$WORK/err"; then fail "--sample with --trajectory accepted"; fi
grep -q "excludes" "$WORK/err" || fail "--sample with --trajectory: $(cat "$WORK/err")"
echo "ok: --run's options refused with --trajectory"
echo "PASS"
