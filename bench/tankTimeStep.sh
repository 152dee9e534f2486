#!/usr/bin/env bash
# Whether a still tank stays still as the time step shrinks: hydrostaticTank2D (or 3D) at one spacing, run at
# several deltaT with the template's schemes and with the other form of freeSurface.densityPart (everywhere, the
# paper's, where the template leaves the number-density part of Eq. (10) out beside the surface, and the reverse). A scheme whose motion grows as dt shrinks makes "reduce deltaT" the
# wrong advice (doc/validation.md, "The time step"). Writes
#   template,spacing,deltaT,densityPart,steps,wall_time_s,max_speed,max_speed_over_sqrt_gH,rms_speed_over_sqrt_gH,bottom_pressure_rel_error
#   [TEMPLATE=hydrostaticTank2D] [SPACING=0.02] [END=1.0] bench/tankTimeStep.sh [DELTATS="1e-3 5e-4 2.5e-4"] [OUT=bench/results/tankTimeStep.csv]
# One thread per run. About 3 minutes at the defaults on one core.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
template="${TEMPLATE:-hydrostaticTank2D}"
spacing="${SPACING:-0.02}"
end="${END:-1.0}"
deltas="${1:-1e-3 5e-4 2.5e-4}"
out="${2:-$root/bench/results/tankTimeStep.csv}"
. "$root/etc/bashrc"
export MMPS_ROOT="$root"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$(dirname "$out")"
echo "template,spacing,deltaT,densityPart,steps,wall_time_s,max_speed,max_speed_over_sqrt_gH,rms_speed_over_sqrt_gH,bottom_pressure_rel_error" > "$out"
own=$(mmpsDictionary -case "$root/caseTemplates/$template" system/mpsSchemes -entry freeSurface/densityPart 2>/dev/null || echo everywhere)
other=everywhere
[ "$own" = everywhere ] && other=awayFromSurface  # the other form beside the template's own
for dt in $deltas; do
  for part in template "$other"; do
    c="$work/${template}_${dt}_$part"
    cp -r "$root/caseTemplates/$template" "$c"
    mmpsDictionary -case "$c" system/generateDict -entry spacing -set "$spacing" > /dev/null
    mmpsDictionary -case "$c" system/controlDict -entry deltaT -set "$dt" > /dev/null
    mmpsDictionary -case "$c" system/controlDict -entry endTime -set "$end" > /dev/null
    mmpsDictionary -case "$c" system/controlDict -entry threads -set 1 > /dev/null
    [ "$part" = template ] || mmpsDictionary -case "$c" system/mpsSchemes -entry freeSurface/densityPart -set "$part" > /dev/null
    name=$(mmpsDictionary -case "$c" system/mpsSchemes -entry freeSurface/densityPart 2>/dev/null || echo everywhere)
    if ! "$c/Allrun" > "$c/log.Allrun" 2>&1; then
      echo "$template,$spacing,$dt,$name,failed,,,,," >> "$out"
      echo "deltaT $dt, densityPart $name: the run failed: $(grep -h 'error' "$c"/log.mmps* | tail -1 | cut -c1-160)"
      continue
    fi
    IFS=, read -r _ _ steps wall _ < <(tail -n 1 "$c/postProcessing/solverPerformance.csv")
    python3 - "$c" "$template,$spacing,$dt,$name,$steps,$wall" >> "$out" <<'PY'
import csv, sys
case, prefix = sys.argv[1:]
rows = {r["quantity"]: r for r in csv.DictReader(open(f"{case}/postProcessing/validation.csv"))}
speeds = [float(r["max_speed"]) for r in csv.DictReader(open(f"{case}/postProcessing/stability.csv"))]
print(",".join([prefix, f"{max(speeds):.4g}", f"{float(rows['max_speed_over_sqrt_gH']['value']):.4g}",
                f"{float(rows['rms_speed_over_sqrt_gH']['value']):.4g}",
                f"{float(rows['bottom_pressure']['rel_error']):.4g}"]))
PY
    tail -n 1 "$out"
  done
done
{ command -v column >/dev/null && column -s, -t || tr , "\t"; } < "$out"
