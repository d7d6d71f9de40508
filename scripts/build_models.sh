#!/usr/bin/env bash
# Rebuilds the four shipped planners from nothing, reproducibly by seed: collect D_0.4 and
# D_1.0 (600 s each), hallucinate each with both techniques, train one network per pair.
# Writes models/{lfh,hlsd}-{0.4,1.0}.model, a learning curve and a short report for each.
# Usage: scripts/build_models.sh [seed, default 1] [output dir, default models]
set -euo pipefail
cd "$(dirname "$0")/.."
SEED="${1:-1}"
OUT="${2:-models}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

# The mirage CLI: MIRAGE_BIN=path/to/mirage reuses a build, else the release preset's.
source scripts/mirage_cli.sh
mkdir -p "$OUT"

total_start=$(date +%s)
for speed in 0.4 1.0; do
  "$MIRAGE" collect --dataset "d$speed" --seed "$SEED" --out "$WORK/d$speed.run"
  for technique in most-constrained minimal; do
    name="$([ "$technique" = minimal ] && echo hlsd || echo lfh)-$speed"
    samples="$WORK/$name.samples"
    # HLSD's own horizon and scan clip (config/hlsd.textproto); LfH uses the defaults.
    config=()
    [ "$technique" = minimal ] && config=(--config config/hlsd.textproto)
    start=$(date +%s.%N)
    "$MIRAGE" hallucinate --run "$WORK/d$speed.run" -t "$technique" --seed "$SEED" \
      "${config[@]}" --out "$samples"
    mid=$(date +%s.%N)
    "$MIRAGE" train --samples "$samples" --name "$name" --seed "$SEED" "${config[@]}" \
      --out "$OUT/$name.model" --curve "$OUT/$name.curve.png" | tee "$WORK/$name.train.txt"
    end=$(date +%s.%N)
    {
      echo "# $name"
      echo
      echo "Technique \`$technique\` on data set D_$speed (600 s of exploration at 50 Hz, seed $SEED)${config[1]:+, settings from \`${config[1]}\`}."
      echo "Rebuilt by \`scripts/build_models.sh $SEED\` on $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores), $(date -u +%Y-%m-%d)."
      echo
      echo '```'
      "$MIRAGE" inspect "$samples" | sed -n 1,2p
      "$MIRAGE" inspect "$OUT/$name.model" | sed -n 1,3p
      echo '```'
      echo
      echo "| step | time |"
      echo "| --- | --- |"
      printf '| hallucinate | %.1f s |\n' "$(echo "$mid - $start" | bc)"
      printf '| train | %.1f s |\n' "$(echo "$end - $mid" | bc)"
      echo
      echo "$(grep '^wrote' "$WORK/$name.train.txt" | sed "s|$OUT/||")"
      echo
      echo "Losses are mean squared errors of the standardised (v, w). Learning curve: \`$name.curve.png\`."
    } > "$OUT/$name.md"
  done
done
echo "all four planners rebuilt in $(( $(date +%s) - total_start )) s:"
ls -l "$OUT"/*.model
