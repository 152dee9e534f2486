#!/usr/bin/env bash
# Runs a case template on stiff settings and checks its postProcessing/stability.csv (checkStability.py).
#   runStability.sh SOURCE_ROOT WORK_DIR TEMPLATE SPACING END_TIME [FILE:ENTRY=VALUE ...] -- [checkStability options]
set -euo pipefail
root="$1"; work="$2"; template="$3"; spacing="$4"; end="$5"; shift 5
sets=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do sets+=("$1"); shift; done
shift || true
case_dir="$work/stability_$template"
rm -rf "$case_dir"; mkdir -p "$work"
cp -r "$root/caseTemplates/$template" "$case_dir"
export MMPS_ROOT="$root"
. "$root/etc/bashrc"
mmpsDictionary -case "$case_dir" system/generateDict -entry spacing -set "$spacing"
mmpsDictionary -case "$case_dir" system/controlDict -entry endTime -set "$end"
for s in "${sets[@]}"; do  # FILE:ENTRY=VALUE
  file="${s%%:*}"; rest="${s#*:}"
  mmpsDictionary -case "$case_dir" "$file" -entry "${rest%%=*}" -set "${rest#*=}"
done
cd "$case_dir"
mmpsGenerate > log.mmpsGenerate
status=0
mmpsSolver > log.mmpsSolver 2>&1 || status=$?
tail -n 4 log.mmpsSolver
[ $status -eq 0 ] || echo "mmpsSolver failed (exit $status): the end-time check below fails"
python3 "$root/utilities/python/checkStability.py" -case . -end "$end" "$@"
