#!/usr/bin/env bash
# A short two-phase run through every app (label "smoke"; the sanitizer build runs it): risingBubble2D at
# l0 = 0.04 to t = 0.1 with the bubbles function object and vorticity output, a restart to t = 0.15, then each
# post-processing utility, and mmpsDictionary's edits of a region. Passes when every app exits 0 and writes its file, and the energy, pressureJump
# and probes function objects equal their utilities at the written times.
#   smoke.sh SOURCE_ROOT WORK_DIR
set -euo pipefail
root="$1"; c="$2/smoke"
. "$root/etc/bashrc"
mkdir -p "$2"; rm -rf "$c"; cp -r "$root/caseTemplates/risingBubble2D" "$c"
mmpsDictionary -case "$c" system/generateDict -entry spacing -set 0.04 > /dev/null
mmpsDictionary -case "$c" system/controlDict -entry endTime -set 0.1 > /dev/null
cat > "$c/system/controlDict" <<'DICT'
endTime: 0.1
deltaT: 2.0e-3
writeInterval: 0.05
writeFields: [vorticity]
functions:
  bubbles: {type: bubbles, interval: 0.01, phase: gas}
  jumpRun: {type: pressureJump, interval: 0.05, phase: gas}
  energyRun: {type: energy, interval: 0.05}
  probesRun: {type: probes, interval: 0.05, points: [[0.5, 0.5], [0.5, 1.2], [0.05, 0.1]]}
DICT
# mmpsDictionary -set adds a missing entry, as foamDictionary's does: into an existing block and as a new block
# (both the defaults, so the run is the template's).
mmpsDictionary -case "$c" system/mpsSchemes -entry viscosity/scheme -set explicit > /dev/null
mmpsDictionary -case "$c" system/mpsSchemes -entry particleShifting/enabled -set false > /dev/null
for e in viscosity/scheme:explicit viscosity/interfaceMean:arithmetic particleShifting/enabled:false; do
  got=$(mmpsDictionary -case "$c" system/mpsSchemes -entry "${e%%:*}")
  [ "$got" = "${e#*:}" ] || { echo "FAIL: mmpsDictionary reads ${e%%:*} = '$got' after -set, expected '${e#*:}'"; exit 1; }
done
# -set replaces a whole region, -add appends one, -remove takes it out again: the regions end as the template's.
gd="$c/system/generateDict"; cp "$gd" "$c/generateDict.template"
mmpsDictionary -case "$c" system/generateDict -entry regions/1 -set '{type: circle, centre: [0.5, 0.6], radius: 0.2, phase: gas}'
mmpsDictionary -case "$c" system/generateDict -entry regions -add '{type: circle, centre: [0.5, 1.5], radius: 0.1, phase: gas}'
[ "$(mmpsDictionary -case "$c" system/generateDict -entry regions/2/centre)" = "[0.5, 1.5]" ] || { echo "FAIL: mmpsDictionary -add"; exit 1; }
mmpsDictionary -case "$c" system/generateDict -entry regions/2 -remove
mmpsDictionary -case "$c" system/generateDict -entry regions/1 -set '{type: circle, centre: [0.5, 0.5], radius: 0.25, phase: gas}'
cmp -s "$gd" "$c/generateDict.template" || { echo "FAIL: mmpsDictionary -set/-add/-remove of a region:"; diff "$gd" "$c/generateDict.template"; exit 1; }
mmpsGenerate -case "$c" > "$c/log.mmpsGenerate"
mmpsSolver -case "$c" > "$c/log.mmpsSolver"
mmpsDictionary -case "$c" system/controlDict -entry endTime -set 0.15 > /dev/null
printf 'startFrom: latestTime\n' >> "$c/system/controlDict"
mmpsSolver -case "$c" > "$c/log.mmpsSolver.restart"
mmpsBubbles -case "$c" > "$c/log.mmpsBubbles"
mmpsPressureJump -case "$c" -phase gas > "$c/log.mmpsPressureJump"
mmpsSample -case "$c" -line 0.5,0,0.5,2 -name axis > "$c/log.mmpsSample"
mmpsSample -case "$c" -at "0.5,0.5;0.5,1.2;0.05,0.1" -name probes > "$c/log.mmpsSample.probes"
mmpsEnergy -case "$c" > "$c/log.mmpsEnergy"
mmpsDensityProfile -case "$c" -time 0,0.15 > "$c/log.mmpsDensityProfile"
for f in bubbles pressureJump axis energy densityProfile stability; do
  [ -s "$c/postProcessing/$f.csv" ] || { echo "FAIL: postProcessing/$f.csv missing"; exit 1; }
done
# The function objects give what the utilities give at the same times (same code, same columns).
for pair in "energyRun energy" "jumpRun pressureJump" "probesRun probes"; do
  set -- $pair
  cmp -s "$c/postProcessing/$1.csv" "$c/postProcessing/$2.csv" || {
    echo "FAIL: postProcessing/$1.csv (function object) differs from $2.csv (utility)"; diff "$c/postProcessing/$1.csv" "$c/postProcessing/$2.csv" | head; exit 1; }
done
python3 -c "import meshio, sys; m = meshio.read('$c/0.15/particles.vtu'); sys.exit(0 if 'vorticity' in m.point_data else 1)" \
  || { echo "FAIL: no vorticity in 0.15/particles.vtu"; exit 1; }
echo "smoke: every app ran; $(tail -n 1 "$c/log.mmpsEnergy")"
