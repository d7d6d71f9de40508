#!/usr/bin/env bash
# `mirage plot`: a line chart from a CSV file (the shape scripts/link_results.sh draws); bad input
# refused with exit 2, the file, column or row named, and no picture written (an older one kept).
# Usage: plot_command_test.sh path/to/mirage
set -euo pipefail
MIRAGE="$1"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
is_png() { head -c 8 "$1" | od -An -tx1 | grep "89 50 4e 47 0d 0a 1a 0a" >/dev/null; }
expect_exit2() {  # expect_exit2 "what" "needle in stderr" OUT cmd...
  local what="$1" needle="$2" out="$3" status=0; shift 3
  "$@" >"$WORK/out" 2>"$WORK/err" || status=$?
  [ "$status" -eq 2 ] || fail "$what: exit $status, not 2 ($(cat "$WORK/err"))"
  grep -qF -- "$needle" "$WORK/err" || fail "$what: no '$needle' in: $(cat "$WORK/err")"
  [ ! -e "$out" ] || fail "$what: $out was written"
  echo "ok: $what"
}

# The link summary: 3 policies x 2 modes x 6 delays, rows in no particular x order.
awk 'BEGIN {
  print "policy,mode,delay_ms,runs,success,collision,score,rtt_p50_ms"
  split("lfh-1.0 hlsd-1.0 dwa", policies, " "); split("sync predictive", modes, " ")
  split("200 0 10 25 50 100", delays, " ")
  for (p = 1; p <= 3; ++p) for (m = 1; m <= 2; ++m) for (d = 1; d <= 6; ++d) {
    drop = (m == 1 ? 0.003 : 0.001) * delays[d]; s = 0.95 - 0.1 * p - drop; if (s < 0) s = 0
    printf "%s,%s,%d,200,%.3f,%.3f,%.4f,%.1f\n", policies[p], modes[m], delays[d], s, 1 - s, 0.4 * s, 2 * delays[d] + 1
  } }' >"$WORK/summary.csv"
PLOT=("$MIRAGE" plot --csv "$WORK/summary.csv" --x delay_ms --y success,score --series policy,mode)

"${PLOT[@]}" --title "BARN over a link: 200 worlds, jitter 20 %, 1 % loss" \
  --x-label "one-way delay (ms)" -o "$WORK/link.png" >"$WORK/link.txt" || fail "link: exit $?"
is_png "$WORK/link.png" || fail "link: not a PNG"
[ "$(wc -c <"$WORK/link.png")" -gt 10000 ] || fail "link: PNG too small"
grep -qF "wrote $WORK/link.png (2 panels, 6 series, 36 rows)" "$WORK/link.txt" ||
  fail "link: $(cat "$WORK/link.txt")"
echo "ok: the link summary drawn (PNG)"
[ -z "${PLOT_TEST_KEEP:-}" ] || cp "$WORK/link.png" "$PLOT_TEST_KEEP"

"$MIRAGE" plot --csv "$WORK/summary.csv" --x rtt_p50_ms --y score --series mode --log-x \
  --y-label "BARN score" --width 640 --height 480 -o "$WORK/rtt.svg" >/dev/null ||
  fail "svg: exit $?"
grep -q "<svg" "$WORK/rtt.svg" || fail "svg: not an SVG"
"$MIRAGE" plot --csv "$WORK/summary.csv" --x delay_ms --y success -o "$WORK/plain.png" >/dev/null ||
  fail "no --series: exit $?"
is_png "$WORK/plain.png" || fail "no --series: not a PNG"
echo "ok: SVG, --log-x, --y-label, sizes, one series"

# Bad input: exit 2, what is wrong named, no picture.
N="$WORK/never.png"
expect_exit2 "a missing file" "nope.csv" "$N" \
  "$MIRAGE" plot --csv "$WORK/nope.csv" --x delay_ms --y success -o "$N"
: >"$WORK/empty.csv"
expect_exit2 "an empty file" "empty.csv: no header" "$N" \
  "$MIRAGE" plot --csv "$WORK/empty.csv" --x delay_ms --y success -o "$N"
head -1 "$WORK/summary.csv" >"$WORK/header_only.csv"
expect_exit2 "no rows" "header_only.csv: no rows" "$N" \
  "$MIRAGE" plot --csv "$WORK/header_only.csv" --x delay_ms --y success -o "$N"
expect_exit2 "an unknown x column" "no column 'delay' (--x)" "$N" \
  "$MIRAGE" plot --csv "$WORK/summary.csv" --x delay --y success -o "$N"
expect_exit2 "an unknown y column" "no column 'speed' (--y)" "$N" "${PLOT[@]/success,score/success,speed}" -o "$N"
expect_exit2 "an unknown series column" "no column 'planner' (--series)" "$N" \
  "$MIRAGE" plot --csv "$WORK/summary.csv" --x delay_ms --y success --series planner -o "$N"
sed '5s/,0\.[0-9]*,/,n\/a,/' "$WORK/summary.csv" >"$WORK/text_y.csv"
expect_exit2 "a non-numeric y" "text_y.csv:5: column 'success': 'n/a' is not a finite number" "$N" \
  "$MIRAGE" plot --csv "$WORK/text_y.csv" --x delay_ms --y success -o "$N"
sed '3s/,sync,[0-9]*,/,sync,soon,/' "$WORK/summary.csv" >"$WORK/text_x.csv"
expect_exit2 "a non-numeric x" "text_x.csv:3: column 'delay_ms': 'soon'" "$N" \
  "$MIRAGE" plot --csv "$WORK/text_x.csv" --x delay_ms --y success -o "$N"
sed '4s/,200,/,/' "$WORK/summary.csv" >"$WORK/short_row.csv"
expect_exit2 "a short row" "short_row.csv:4: expected 8 fields, got 7" "$N" \
  "$MIRAGE" plot --csv "$WORK/short_row.csv" --x delay_ms --y success -o "$N"
expect_exit2 "an unknown extension" "must end in .png or .svg" "$WORK/never.jpg" \
  "${PLOT[@]}" -o "$WORK/never.jpg"
expect_exit2 "a width below 100" "--width and --height must be in [100, 32767]" "$N" \
  "${PLOT[@]}" --width 99 -o "$N"
expect_exit2 "a height above 32767" "got 1000 x 32768" "$N" "${PLOT[@]}" --height 32768 -o "$N"
expect_exit2 "x <= 0 on a log axis" "cannot be shown on a log x axis" "$N" "${PLOT[@]}" --log-x -o "$N"

# A failed plot leaves an existing picture as it was.
cp "$WORK/link.png" "$WORK/kept.png"
"$MIRAGE" plot --csv "$WORK/text_y.csv" --x delay_ms --y success -o "$WORK/kept.png" \
  2>/dev/null && fail "kept: exit 0"
cmp -s "$WORK/link.png" "$WORK/kept.png" || fail "kept: the old picture was changed"
echo "ok: a failed plot keeps the old picture"
echo "PASS"
