#!/usr/bin/env bash
# Malformed cases end with exit code 1, one error line naming the file (and key), and nothing overwritten.
#   badInput.sh SOURCE_ROOT WORK_DIR
set -uo pipefail
root="$1"; work="$2"
. "$root/etc/bashrc"
fails=0
mkdir -p "$work"
base="$work/badInputBase"
rm -rf "$base"; cp -r "$root/caseTemplates/damBreak2D" "$base"
mmpsDictionary -case "$base" system/generateDict -entry spacing -set 0.0146 >/dev/null
mmpsGenerate -case "$base" > /dev/null || { echo "FAIL: base case does not generate"; exit 1; }

# expect APP NAME FILE EDIT_ENTRY VALUE EXPECTED_TEXT: sets one entry (or replaces the file when ENTRY is '-')
expect() {
  local app="$1" name="$2" file="$3" entry="$4" value="$5" text="$6"
  local c="$work/bad_$name"
  rm -rf "$c"; cp -r "$base" "$c"
  if [ "$entry" = "-" ]; then printf '%b' "$value" > "$c/$file"; else
    mmpsDictionary -case "$c" "$file" -entry "$entry" -set "$value" > /dev/null 2>&1 || { printf '%b\n' "$value" >> "$c/$file"; }
  fi
  local before; before=$(md5sum "$c/0/particles.vtu")
  "$app" -case "$c" > "$c/stdout" 2> "$c/stderr"; local rc=$?
  local lines; lines=$(grep -c . "$c/stderr")
  if [ $rc -ne 1 ] || [ "$lines" -ne 1 ] || ! grep -qF "$file" "$c/stderr" || ! grep -qF "$text" "$c/stderr" \
     || [ "$before" != "$(md5sum "$c/0/particles.vtu")" ]; then
    echo "FAIL $name: rc=$rc, stderr: $(cat "$c/stderr")"; fails=$((fails + 1))
  else
    echo "ok   $name: $(cat "$c/stderr")"
  fi
}
expect mmpsSolver yamlSyntax system/controlDict - 'endTime: [0.4\ndeltaT: 1e-3\nwriteInterval: 0.1\n' "YAML syntax error"
expect mmpsSolver unknownKey system/controlDict - 'endTime: 0.4\ndeltaT: 1e-3\nwriteIntervall: 0.1\n' "did you mean 'writeInterval'"
expect mmpsSolver wrongType system/controlDict endTime soon "expected a number"
expect mmpsSolver missingKey system/controlDict - 'endTime: 0.4\nwriteInterval: 0.1\n' "key 'deltaT'"
expect mmpsSolver negativeEndTime system/controlDict endTime -1 "expected a number >= 0"
expect mmpsSolver zeroWriteInterval system/controlDict writeInterval 0 "expected a number > 0"
expect mmpsSolver zeroSpacing system/generateDict spacing 0 "expected a number > 0"
expect mmpsSolver negativeDensity constant/physicalProperties phases/water/rho -1000 "key 'phases.water.rho'"
expect mmpsSolver negativeViscosity constant/physicalProperties phases/water/mu -1 "key 'phases.water.mu'"
expect mmpsSolver gravityDimension constant/physicalProperties gravity '[0, -9.81, 0]' "expected 2 components"
expect mmpsGenerate regionOutside system/generateDict regions/0/max '[0.7, 0.292]' "outside the domain"
expect mmpsGenerate noFluid system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.1, 0.1], empty: true}\n' "no fluid particles"
expect mmpsGenerate unresolvedRegion system/generateDict - 'spacing: 0.0146\ndomain: {min: [0, 0], max: [0.584, 0.365]}\nregions:\n  - {type: box, min: [0, 0], max: [0.146, 0.292], phase: water}\n  - {type: circle, centre: [0.3, 0.1], radius: 0.002, phase: water}\n' "too coarse"
expect mmpsSolver missingFile system/mpsSolution - 'pressure: {solver: LU}\n' "expected one of CG, CHOLMOD"
expect mmpsSolver soundSpeedUnknownPhase system/mpsSchemes compressibility '{soundSpeed: {air: 340}}' "unknown phase 'air'"
expect mmpsSolver soundSpeedNotCompressible system/mpsSchemes compressibility '{soundSpeed: {water: 1500}}' "is not compressible"
expect mmpsSolver smoothingRadiusRange system/mpsSchemes surfaceTension '{smoothingRadius: 9}' "between 1.5 and 6"
echo "$fails failures"
[ $fails -eq 0 ]
