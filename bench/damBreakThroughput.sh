#!/usr/bin/env bash
# Throughput of the CPU backend: particle-steps per second of damBreak2D at two spacings,
# median of REPEATS runs each (this machine is noisy: read the median and the ratio, not one run).
#   bench/damBreakThroughput.sh [REPEATS=3] [OUT=bench/results/damBreakThroughput.csv]
# Needs a build (./Alltest or ./Allrun). Not part of ctest: benchmarks are not tests.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
repeats="${1:-3}"
out="${2:-$root/bench/results/damBreakThroughput.csv}"
. "$root/etc/bashrc"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$(dirname "$out")"
echo "spacing,particles,fluid_particles,steps,median_wall_time_s,median_particle_steps_per_s,repeats,threads" > "$out"
for spacing in 0.0073 0.00365; do
  rates=(); walls=()
  for r in $(seq "$repeats"); do
    c="$work/db_$spacing"
    rm -rf "$c"; cp -r "$root/caseTemplates/damBreak2D" "$c"
    mmpsDictionary -case "$c" system/generateDict -entry spacing -set "$spacing"
    mmpsDictionary -case "$c" system/controlDict -entry endTime -set 0.1
    mmpsDictionary -case "$c" system/controlDict -entry writeInterval -set 0.1
    mmpsGenerate -case "$c" > /dev/null
    mmpsSolver -case "$c" > "$c/log.mmpsSolver"
    IFS=, read -r particles fluid steps wall rate _ < <(tail -n 1 "$c/postProcessing/solverPerformance.csv")
    rates+=("$rate"); walls+=("$wall")
  done
  median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
  echo "$spacing,$particles,$fluid,$steps,$(median "${walls[@]}"),$(median "${rates[@]}"),$repeats,$(nproc)" >> "$out"
done
{ command -v column >/dev/null && column -s, -t || tr , "\t"; } < "$out"
