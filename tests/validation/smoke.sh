#!/usr/bin/env bash
# A short two-phase run through every app (label "smoke"; the sanitizer build runs it): risingBubble2D at
# l0 = 0.04 to t = 0.1 with the bubbles function object and vorticity output, a restart to t = 0.15, then each
# post-processing utility. Passes when every app exits 0 and writes its file.
#   smoke.sh SOURCE_ROOT WORK_DIR
set -euo pipefail
root="$1"; c="$2/smoke"
. "$root/etc/bashrc"
rm -rf "$c"; cp -r "$root/caseTemplates/risingBubble2D" "$c"
mmpsDictionary -case "$c" system/generateDict -entry spacing -set 0.04 > /dev/null
mmpsDictionary -case "$c" system/controlDict -entry endTime -set 0.1 > /dev/null
printf 'writeFields: [vorticity]\n' >> "$c/system/controlDict"
mmpsGenerate -case "$c" > "$c/log.mmpsGenerate"
mmpsSolver -case "$c" > "$c/log.mmpsSolver"
mmpsDictionary -case "$c" system/controlDict -entry endTime -set 0.15 > /dev/null
printf 'startFrom: latestTime\n' >> "$c/system/controlDict"
mmpsSolver -case "$c" > "$c/log.mmpsSolver.restart"
mmpsBubbles -case "$c" > "$c/log.mmpsBubbles"
mmpsPressureJump -case "$c" -time latestTime > "$c/log.mmpsPressureJump"
mmpsSample -case "$c" -line 0.5,0,0.5,2 -name axis > "$c/log.mmpsSample"
mmpsEnergy -case "$c" > "$c/log.mmpsEnergy"
mmpsDensityProfile -case "$c" -time 0,0.15 > "$c/log.mmpsDensityProfile"
for f in bubbles pressureJump axis energy densityProfile stability; do
  [ -s "$c/postProcessing/$f.csv" ] || { echo "FAIL: postProcessing/$f.csv missing"; exit 1; }
done
python3 -c "import meshio, sys; m = meshio.read('$c/0.15/particles.vtu'); sys.exit(0 if 'vorticity' in m.point_data else 1)" \
  || { echo "FAIL: no vorticity in 0.15/particles.vtu"; exit 1; }
echo "smoke: every app ran; $(tail -n 1 "$c/log.mmpsEnergy")"
