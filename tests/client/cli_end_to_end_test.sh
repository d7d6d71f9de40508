#!/usr/bin/env bash
# End-to-end test of the `mirage` binary: the offline pipeline as a user runs it, and the
# errors a user gets for bad input. Usage: cli_end_to_end_test.sh path/to/mirage
set -euo pipefail
MIRAGE="$1"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_fail() {  # expect_fail "what" "needle in stderr" cmd...
  local what="$1" needle="$2"; shift 2
  if "$@" >"$WORK/out" 2>"$WORK/err"; then fail "$what: succeeded"; fi
  grep -qF -- "$needle" "$WORK/err" || { cat "$WORK/err" >&2; fail "$what: no '$needle' in stderr"; }
  echo "ok: $what"
}

"$MIRAGE" --help | grep >/dev/null "collect" || fail "--help lists no commands"
for c in collect hallucinate train render inspect; do
  "$MIRAGE" "$c" --help >/dev/null || fail "$c --help"
done

"$MIRAGE" collect --dataset d1.0 --duration 30 --seed 3 --out "$WORK/d1.run" | tee "$WORK/collect.txt"
grep -q "1501 records" "$WORK/collect.txt" || fail "30 s at 50 Hz should be 1501 records"
"$MIRAGE" inspect "$WORK/d1.run" | grep >/dev/null "recorded run, data set d1.0, seed 3" || fail "inspect run"

"$MIRAGE" hallucinate --run "$WORK/d1.run" -t minimal --out "$WORK/d1.min" --threads 2
"$MIRAGE" hallucinate --run "$WORK/d1.run" -t most-constrained --out "$WORK/d1.mc"
"$MIRAGE" inspect "$WORK/d1.min" | grep >/dev/null "technique minimal" || fail "inspect minimal samples"
"$MIRAGE" inspect "$WORK/d1.mc" | grep >/dev/null "technique most-constrained" || fail "inspect mc samples"

# Same seed, same bytes; the files are complete (no temporary left behind).
"$MIRAGE" hallucinate --run "$WORK/d1.run" -t minimal --out "$WORK/d1.min2" --threads 1
cmp "$WORK/d1.min" "$WORK/d1.min2" || fail "hallucinate is not repeatable across thread counts"
ls "$WORK" | grep >/dev/null "\.tmp\." && fail "temporary files left behind"

# Training: a short run of the real command; the model and its learning curve are written.
printf 'train { max_epochs: 2 batch_size: 64 }\n' > "$WORK/train.textproto"
"$MIRAGE" train --samples "$WORK/d1.min" --config "$WORK/train.textproto" --name t \
  --out "$WORK/t.model" | tee "$WORK/train.txt"
grep -q "validation loss" "$WORK/train.txt" || fail "train printed no losses"
[ -s "$WORK/t.model.curve.png" ] || fail "no learning curve"
"$MIRAGE" inspect "$WORK/t.model" | grep >/dev/null "model 't'" || fail "inspect model"
head -c 5000 "$WORK/t.model" > "$WORK/cut.model"
expect_fail "truncated model" "cut.model: truncated" "$MIRAGE" inspect "$WORK/cut.model"
expect_fail "run as samples" "holds recorded run, expected training samples" \
  "$MIRAGE" train --samples "$WORK/d1.run" --out "$WORK/never"

"$MIRAGE" render --run "$WORK/d1.run" --sample 200 --out "$WORK/pic.png"
head -c 8 "$WORK/pic.png" | od -An -tx1 | grep >/dev/null "89 50 4e 47 0d 0a 1a 0a" || fail "not a PNG"
"$MIRAGE" render --run "$WORK/d1.run" --sample 200 -t minimal --out "$WORK/pic.svg"
grep -q "<svg" "$WORK/pic.svg" || fail "not an SVG"

# Bad input: clear errors naming the problem, and nothing written.
head -c 1000 "$WORK/d1.run" > "$WORK/truncated.run"
expect_fail "truncated run" "truncated.run: truncated" "$MIRAGE" inspect "$WORK/truncated.run"
cp "$WORK/d1.min" "$WORK/flipped.min"
printf '\xff' | dd of="$WORK/flipped.min" bs=1 seek=5000 conv=notrunc status=none
expect_fail "corrupt samples" "flipped.min: corrupt payload" "$MIRAGE" inspect "$WORK/flipped.min"
expect_fail "foreign file" "not a Mirage data file" "$MIRAGE" inspect "$WORK/pic.png"
expect_fail "samples as run" "holds training samples, expected recorded run" \
  "$MIRAGE" hallucinate --run "$WORK/d1.min" --out "$WORK/never"
expect_fail "unknown technique" "unknown technique" \
  "$MIRAGE" hallucinate --run "$WORK/d1.run" -t nope --out "$WORK/never"
printf 'lidar { beams: 720 colour: 3 }\n' > "$WORK/bad.textproto"
expect_fail "unknown config key" "bad.textproto: 1:" \
  "$MIRAGE" hallucinate --run "$WORK/d1.run" --config "$WORK/bad.textproto" --out "$WORK/never"
expect_fail "render past the end" "past the run" \
  "$MIRAGE" render --run "$WORK/d1.run" --sample 99999 --out "$WORK/never.png"
expect_fail "render unknown format" ".png" \
  "$MIRAGE" render --run "$WORK/d1.run" --sample 10 --out "$WORK/never.gif"
[ -e "$WORK/never" ] || [ -e "$WORK/never.png" ] || [ -e "$WORK/never.gif" ] && fail "a file was written on error"
echo "cli end-to-end: all checks passed"
