#!/usr/bin/env bash
# risingBubble3D at several spacings, each to END (0.8 s: past DROPS' rise-velocity peak at t = 0.52 and the
# plateau after ours, which at l0 = 0.04 is still at +4 % at t = 0.6), against DROPS:
# whether the peak converges. Runs the template's solver on THREADS threads per run, the runs one after the other,
# and writes bench/results/risingBubble3DSpacing.csv and .png (bench/risingBubble3DSpacing.py).
#   bench/risingBubble3DSpacing.sh [SPACINGS="0.0625 0.04 0.0333333333333333"] [END=0.8] [THREADS=2] [WORK=temporary]
# About 3 hours on 2 cores for the default spacings (1/30 alone about 2 h); WORK keeps the cases.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
spacings="${1:-0.0625 0.04 0.0333333333333333}"
end="${2:-0.8}"
threads="${3:-2}"
work="${4:-}"
. "$root/etc/bashrc"
if [ -z "$work" ]; then work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT; fi
mkdir -p "$work" "$root/bench/results"
cases=()
for spacing in $spacings; do
  c="$work/rb3_$spacing"
  rm -rf "$c"; cp -r "$root/caseTemplates/risingBubble3D" "$c"
  mmpsDictionary -case "$c" system/generateDict -entry spacing -set "$spacing" > /dev/null
  mmpsDictionary -case "$c" system/controlDict -entry endTime -set "$end" > /dev/null
  mmpsGenerate -case "$c" > "$c/log.mmpsGenerate"
  OMP_NUM_THREADS="$threads" mmpsSolver -case "$c" > "$c/log.mmpsSolver" 2>&1 || { echo "l0 = $spacing: the run failed: $(tail -1 "$c/log.mmpsSolver")"; continue; }
  echo "l0 = $spacing: $(grep 'wall time' "$c/log.mmpsSolver" | tail -1)"
  cases+=("$c")
done
python3 "$root/bench/risingBubble3DSpacing.py" -reference "$root/caseTemplates/risingBubble3D/reference" \
  -csv "$root/bench/results/risingBubble3DSpacing.csv" -png "$root/bench/results/risingBubble3DSpacing.png" "${cases[@]}"
