#!/usr/bin/env bash
# Divergence and write faults end with a clear message and keep what was computed:
#  1  a run that blows up (risingBubble2D with reGradient 2.1 at l0 = 0.04 and, as the template was before, the gas
#     alone compressible from the lattice state, undamped; doc/validation.md) stops at the
#     speed guard: exit code 1, one error line naming the speed, the bound and the particle, the last good state
#     (the last one within the physical speed bound)
#     as a time directory T/ (restartable) and the failing state as T'.failed/;
#  2  the same with the guard off (maxSpeedRatio: 0) still ends cleanly, on NaN or a particle leaving the domain;
#     In both the closing summary goes to the log and to solverPerformance.csv (end: failed);
#  3  a time directory that cannot be created (a file stands in its place) ends with a message naming it, and the
#     times written before are intact.
#   divergence.sh SOURCE_ROOT WORK_DIR
set -uo pipefail
root="$1"; work="$2/divergence"
. "$root/etc/bashrc"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
rm -rf "$work"; mkdir -p "$work"
base="$work/base"
cp -r "$root/caseTemplates/risingBubble2D" "$base"
mmpsDictionary -case "$base" system/generateDict -entry spacing -set 0.04 > /dev/null
mmpsDictionary -case "$base" system/controlDict -entry endTime -set 1.0 > /dev/null
mmpsDictionary -case "$base" system/controlDict -entry writeInterval -set 0.1 > /dev/null
mmpsGenerate -case "$base" > /dev/null || { echo "FAIL: generate"; exit 1; }
# unstable: the gradient's radius 2.1 with the gas alone compressible (the template's liquid is compressible too),
# and the paper's source kernel and pair viscosity (Eq. 9 and the harmonic mean of Eq. 4): with the template's
# Wendland source and arithmetic mean (since 2026-12-20) this case no longer blows up by t = 1.
unstable() {
  mmpsDictionary -case "$1" system/mpsSchemes -entry sourceKernel -set eq9 > /dev/null
  mmpsDictionary -case "$1" system/mpsSchemes -entry viscosity/interfaceMean -set harmonic > /dev/null
  mmpsDictionary -case "$1" system/mpsSchemes -entry reGradient -set 2.1 > /dev/null
  mmpsDictionary -case "$1" constant/physicalProperties -entry phases/liquid/compressible -set false > /dev/null
  mmpsDictionary -case "$1" system/mpsSchemes -entry compressibility/densityVariation -set 0.01 > /dev/null
  mmpsDictionary -case "$1" system/mpsSchemes -entry compressibility/restState -set lattice > /dev/null
  mmpsDictionary -case "$1" system/mpsSchemes -entry compressibility/acousticDamping -set 0 > /dev/null
}

# check NAME TEXT: exit code 1, one stderr line with TEXT, a good time directory and a .failed one
check() {
  local c="$work/$1" text="$2" rc="$3"
  local lines; lines=$(grep -c . "$c/stderr")
  [ "$rc" -eq 1 ] || fail "$1: exit code $rc, expected 1"
  [ "$lines" -eq 1 ] || fail "$1: $lines error lines, expected 1"
  grep -q "$text" "$c/stderr" || fail "$1: the error does not say '$text': $(cat "$c/stderr")"
  # a PPE that diverges is not one particle's fault: its message names the time and the residual instead
  grep -q "particle id\|pressure Poisson equation diverged at t = " "$c/stderr" || fail "$1: the error does not name the particle"
  local failed; failed=$(ls -d "$c"/*.failed 2>/dev/null | head -1)
  [ -n "$failed" ] && [ -f "$failed/particles.vtu" ] || fail "$1: no T.failed/particles.vtu"
  local good; good=$(grep -o "last good state is [^ ]*" "$c/log" | sed 's/.* is //; s|/$||')
  [ -n "$good" ] && [ -f "$good/particles.vtu" ] && [ -f "$good/uniform/time" ] || fail "$1: no last good time directory ($good)"
  # the good state is one within the physical speed bound (its row of stability.csv), not the step before the guard
  python3 - "$c/postProcessing/stability.csv" "$(basename "$good")" <<'PY' || fail "$1: the last good state is past the speed bound"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if abs(float(r["time"]) - float(sys.argv[2])) <= 1e-6 * max(1.0, float(sys.argv[2]))]
sys.exit(0 if not rows or float(rows[-1]["max_speed"]) <= float(rows[-1]["speed_bound"]) else 1)
PY
  # its run state is of its own time: the next write and each function's next evaluation come after it, within one
  # interval (a restart from it would otherwise skip a write time and keep the failed run's rows)
  python3 - "$good/uniform/time" "$c/system/controlDict" <<'PY' || fail "$1: the last good state's uniform/time is not of its time"
import re, sys
state = open(sys.argv[1]).read()
t = float(re.search(r"^time: (\S+)", state, re.M).group(1))
nxt = float(re.search(r"^nextWrite: (\S+)", state, re.M).group(1))
wi = float(re.search(r"^writeInterval: (\S+)", state, re.M).group(1))
ok = t < nxt <= t + wi * (1 + 1e-9)
for m in re.finditer(r"nextTime: (\S+)", state):
    ok = ok and t < float(m.group(1)) <= t + 0.01 * (1 + 1e-9)  # the template's bubbles function, every 0.01 s
sys.exit(0 if ok else 1)
PY
  # the run's summary is written after a failure too, saying so (not an earlier run's file)
  tail -n 1 "$c/postProcessing/solverPerformance.csv" 2>/dev/null | grep -q ',failed$' ||
    fail "$1: postProcessing/solverPerformance.csv does not record the failed run"
  grep -q "^Failed: .* particle-steps/s" "$c/log" || fail "$1: the log has no closing summary of the failed run"
  echo "$1: $(cat "$c/stderr")"
}

cp -r "$base" "$work/guard"
unstable "$work/guard"
mmpsSolver -case "$work/guard" > "$work/guard/log" 2> "$work/guard/stderr"
check guard "times the physical bound" $?

cp -r "$work/base" "$work/noGuard"
unstable "$work/noGuard"
printf 'maxSpeedRatio: 0\n' >> "$work/noGuard/system/controlDict"
# With the template's mixed compressible term the unguarded run crawls on at dt ~ 1e-5 s for many minutes before NaN; the
# paper's form of Eq. (11) takes it to NaN or out of the domain within seconds, which is what this case checks.
mmpsDictionary -case "$work/noGuard" system/mpsSchemes -entry compressibility/term -set paper > /dev/null
mmpsSolver -case "$work/noGuard" > "$work/noGuard/log" 2> "$work/noGuard/stderr"
check noGuard "NaN or Inf\|left the domain\|diverged" $?

cp -r "$base" "$work/writeFault"
: > "$work/writeFault/0.2"   # a file where the solver must create the directory 0.2
mmpsSolver -case "$work/writeFault" > "$work/writeFault/log" 2> "$work/writeFault/stderr"; rc=$?
[ $rc -eq 1 ] || fail "writeFault: exit code $rc"
grep -q "cannot create '.*0.2'" "$work/writeFault/stderr" || fail "writeFault: $(cat "$work/writeFault/stderr")"
python3 -c "import meshio; meshio.read('$work/writeFault/0.1/particles.vtu')" || fail "writeFault: 0.1 is not intact"
echo "writeFault: $(cat "$work/writeFault/stderr")"

echo "$fails failures"
[ $fails -eq 0 ]
