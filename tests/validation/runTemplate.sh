#!/usr/bin/env bash
# Runs a case template at a given spacing in the build tree and checks its validation.csv.
#   runTemplate.sh SOURCE_ROOT WORK_DIR TEMPLATE SPACING [ENTRY=VALUE ...] -- CHECK [CHECK ...]
set -euo pipefail
root="$1"; work="$2"; template="$3"; spacing="$4"; shift 4
sets=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do sets+=("$1"); shift; done
shift || true
case_dir="$work/$template"
rm -rf "$case_dir"; mkdir -p "$work"
cp -r "$root/caseTemplates/$template" "$case_dir"
export MMPS_ROOT="$root"
. "$root/etc/bashrc"
mmpsDictionary -case "$case_dir" system/generateDict -entry spacing -set "$spacing"
for s in "${sets[@]}"; do  # FILE:ENTRY=VALUE
  file="${s%%:*}"; rest="${s#*:}"
  mmpsDictionary -case "$case_dir" "$file" -entry "${rest%%=*}" -set "${rest#*=}"
done
"$case_dir/Allrun"
checks=()
for c in "$@"; do checks+=(-check "$c"); done
python3 "$root/utilities/python/checkValidation.py" -case "$case_dir" "${checks[@]}"
