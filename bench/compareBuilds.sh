#!/usr/bin/env bash
# Two builds of mmps side by side on one case: the time loop's wall time (the solver's closing summary, without
# the set-up) of each, REPEATS runs interleaved (A B A B ...) so that both see the same machine load, their medians
# and the ratio B / A, and whether the final states agree bit for bit (the last time directory's particles.vtu and
# postProcessing/bubbles.csv when the case has it). For a change meant to keep the results, "identical" is the check.
#   bench/compareBuilds.sh BUILD_A BUILD_B TEMPLATE [SPACING=-] [ENDTIME=0.1] [REPEATS=3] [THREADS=1] [OUT]
# BUILD_A, BUILD_B: build directories (each with bin/mmpsGenerate, bin/mmpsSolver); SPACING - keeps the template's.
# Appends "template,spacing,end_time,threads,build,repeat,steps,wall_time_s" rows to OUT (default
# bench/results/compareBuilds.csv) and prints the medians. Not part of ctest: benchmarks are not tests.
# e.g.  git worktree add /tmp/base HEAD~1 && cmake -S /tmp/base -B /tmp/base/build -DCMAKE_BUILD_TYPE=Release &&
#       cmake --build /tmp/base/build -j 2 && bench/compareBuilds.sh /tmp/base/build build risingBubble3D 0.04 0.02
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -ge 3 ] || { sed -n 2,12p "$0" >&2; exit 1; }
a="$(cd "$1" && pwd)"; b="$(cd "$2" && pwd)"; template="$3"
spacing="${4:--}"; end="${5:-0.1}"; repeats="${6:-3}"; threads="${7:-1}"
out="${8:-$root/bench/results/compareBuilds.csv}"
for build in "$a" "$b"; do
  [ -x "$build/bin/mmpsSolver" ] || { echo "compareBuilds: $build/bin/mmpsSolver not found; build it first" >&2; exit 1; }
done
[ -d "$root/caseTemplates/$template" ] || { echo "compareBuilds: no template caseTemplates/$template" >&2; exit 1; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$(dirname "$out")"
[ -s "$out" ] || echo "template,spacing,end_time,threads,build,repeat,steps,wall_time_s" > "$out"
run() {  # run BUILD LABEL REPEAT: a fresh case, generated and solved with that build's applications
  local c="$work/$2"
  rm -rf "$c"; cp -r "$root/caseTemplates/$template" "$c"
  [ "$spacing" = - ] || "$1/bin/mmpsDictionary" -case "$c" system/generateDict -entry spacing -set "$spacing" > /dev/null
  "$1/bin/mmpsDictionary" -case "$c" system/controlDict -entry endTime -set "$end" > /dev/null
  "$1/bin/mmpsDictionary" -case "$c" system/controlDict -entry writeInterval -set "$end" > /dev/null
  "$1/bin/mmpsDictionary" -case "$c" system/controlDict -entry threads -set "$threads" > /dev/null
  "$1/bin/mmpsGenerate" -case "$c" > "$c/log.mmpsGenerate"
  "$1/bin/mmpsSolver" -case "$c" > "$c/log.mmpsSolver" 2>&1 || { echo "compareBuilds: $1 failed, see:" >&2; tail -5 "$c/log.mmpsSolver" >&2; exit 1; }
  local steps wall
  steps=$(sed -n 's/^End: .*, \([0-9]*\) steps, wall time \([0-9.e+-]*\) s.*/\1/p' "$c/log.mmpsSolver")
  wall=$(sed -n 's/^End: .*, \([0-9]*\) steps, wall time \([0-9.e+-]*\) s.*/\2/p' "$c/log.mmpsSolver")
  echo "$template,$spacing,$end,$threads,$1,$3,$steps,$wall" >> "$out"
  echo "$wall" >> "$work/$2.times"
}
for ((r = 1; r <= repeats; ++r)); do
  run "$a" A "$r"
  run "$b" B "$r"
done
median() { sort -g "$1" | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
ma=$(median "$work/A.times"); mb=$(median "$work/B.times")
echo "$template (spacing $spacing, to t = $end, $threads thread(s), $repeats runs each): A $ma s, B $mb s (medians), B / A = $(awk -v a="$ma" -v b="$mb" 'BEGIN {printf "%.3f", b / a}')"
last=$(ls "$work/A" | grep -E '^[0-9.e+-]+$' | sort -g | tail -1)
same=identical
cmp -s "$work/A/$last/particles.vtu" "$work/B/$last/particles.vtu" || same="different"
if [ -f "$work/A/postProcessing/bubbles.csv" ]; then
  cmp -s "$work/A/postProcessing/bubbles.csv" "$work/B/postProcessing/bubbles.csv" || same="different"
fi
echo "final state (time $last): $same"
