#!/usr/bin/env bash
# Restart and interruption on the rising bubble (risingBubble2D at l0 = 0.04, to t = 0.4):
#  A  one uninterrupted run;
#  B  run to t = 0.1 (a write time), then startFrom: latestTime with endTime 0.4;
#  C  a run stopped by SIGTERM part-way (it writes the current time, the bubbles' interface.vtp too, and exits 0),
#     then restarted;
#  D  a run told to stop by editing controlDict (stopAt: writeNow; a start with it left there is refused), and one whose writeInterval and endTime are
#     edited during the run;
#  E  a restart that finds an incomplete latest time directory (no particles.vtu) skips it and says so;
#  F  A and B again with implicit viscosity, whose pressure predictor carries the last step's pressure
#     acceleration from step to step (the point array pressureAcceleration of particles.vtu);
#  G  mmpsGenerate again in a case that has run, then a fresh run;
#  H  damBreak2D (a free surface) stopped at two write times and restarted;
#  I  A and B again with the extrapolated CG start (mpsSolution pressure.initialGuess);
#  J  a restart from an earlier startTime keeps what it supersedes (time directories, in-run CSV rows);
#  K  a second run from 0 after one that wrote its start state (restState: equilibrium) starts afresh.
# B and C must reproduce A, and F's restart its uninterrupted run, bit for bit at t = 0.4: every particle array,
# and the bubbles and stability CSVs.
#   restart.sh SOURCE_ROOT WORK_DIR
set -uo pipefail
root="$1"; work="$2/restart"
. "$root/etc/bashrc"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
rm -rf "$work"; mkdir -p "$work"
base="$work/base"
cp -r "$root/caseTemplates/risingBubble2D" "$base"
mmpsDictionary -case "$base" system/generateDict -entry spacing -set 0.04 > /dev/null
mmpsDictionary -case "$base" system/controlDict -entry endTime -set 0.4 > /dev/null
mmpsDictionary -case "$base" system/controlDict -entry writeInterval -set 0.1 > /dev/null
mmpsGenerate -case "$base" > /dev/null || { echo "FAIL: generate"; exit 1; }
export OMP_NUM_THREADS=2   # bit-for-bit needs the same threads in every run
set_entry() { mmpsDictionary -case "$1" system/controlDict -entry "$2" -set "$3" > /dev/null; }

# compare.py A B: exit 0 when the particle files and CSVs of two cases are identical at t = 0.4
cat > "$work/compare.py" <<'PY'
import sys, numpy as np, meshio
a, b = sys.argv[1:3]
ma, mb = meshio.read(f"{a}/0.4/particles.vtu"), meshio.read(f"{b}/0.4/particles.vtu")
bad = []
if not np.array_equal(ma.points, mb.points): bad.append(f"points (max diff {np.abs(ma.points - mb.points).max():.3g})")
for k in ma.point_data:
    if not np.array_equal(ma.point_data[k], mb.point_data[k]): bad.append(k)
for f in ("bubbles.csv", "stability.csv"):
    ta, tb = open(f"{a}/postProcessing/{f}").read(), open(f"{b}/postProcessing/{f}").read()
    if ta != tb: bad.append(f"{f} ({ta.count(chr(10))} against {tb.count(chr(10))} lines)")
print("identical" if not bad else "differ: " + ", ".join(bad))
sys.exit(1 if bad else 0)
PY

# A: uninterrupted
cp -r "$base" "$work/A"
mmpsSolver -case "$work/A" > "$work/A/log.mmpsSolver" 2>&1 || fail "A: uninterrupted run failed"

# B: stop at a write time, then restart
cp -r "$base" "$work/B"
set_entry "$work/B" endTime 0.1
mmpsSolver -case "$work/B" > "$work/B/log.1" 2>&1 || fail "B: first leg failed"
set_entry "$work/B" endTime 0.4
set_entry "$work/B" startFrom latestTime
mmpsSolver -case "$work/B" > "$work/B/log.2" 2>&1 || fail "B: restart failed"
grep -q "restart at step" "$work/B/log.2" || fail "B: the restart did not read the run state"
python3 "$work/compare.py" "$work/A" "$work/B" | sed 's/^/B against A: /'; [ "${PIPESTATUS[0]}" -eq 0 ] || fail "B differs from A"

# C: SIGTERM part-way (after the first write), then restart
cp -r "$base" "$work/C"
mmpsSolver -case "$work/C" > "$work/C/log.1" 2>&1 &
pid=$!
for _ in $(seq 600); do [ -f "$work/C/0.1/particles.vtu" ] && break; sleep 0.1; done
sleep 0.3
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 0 ] || fail "C: SIGTERM ended the run with exit code $rc, expected 0"
grep -q "Stopped by SIGTERM" "$work/C/log.1" || fail "C: no 'Stopped by SIGTERM' in the log"
stopped=$(ls "$work/C" | grep -E '^[0-9.e-]+$' | sort -g | tail -1)
echo "C: stopped at t = $stopped"
[ "$stopped" != "0.4" ] || fail "C: the run finished before the signal (the test needs a slower machine or a later signal)"
[ -s "$work/C/postProcessing/bubbles/$stopped/interface.vtp" ] || fail "C: no postProcessing/bubbles/$stopped/interface.vtp beside the stop's particles.vtu"
set_entry "$work/C" startFrom latestTime
mmpsSolver -case "$work/C" > "$work/C/log.2" 2>&1 || fail "C: restart failed"
python3 "$work/compare.py" "$work/A" "$work/C" | sed 's/^/C against A: /'; [ "${PIPESTATUS[0]}" -eq 0 ] || fail "C differs from A"

# D: stopAt writeNow, then an endTime cut, both edited while the solver runs
cp -r "$base" "$work/D"
mmpsSolver -case "$work/D" > "$work/D/log.1" 2>&1 &
pid=$!
for _ in $(seq 600); do [ -f "$work/D/0.1/particles.vtu" ] && break; sleep 0.1; done
set_entry "$work/D" stopAt writeNow
wait $pid; rc=$?
[ $rc -eq 0 ] || fail "D: stopAt writeNow ended with exit code $rc"
grep -q "Stopped by stopAt: writeNow" "$work/D/log.1" || fail "D: the writeNow edit was not seen"
[ -f "$work/D/0.4/particles.vtu" ] && fail "D: the run went on to endTime despite writeNow"
stoppedD=$(ls "$work/D" | grep -E '^[0-9.e-]+$' | sort -g | tail -1)
[ -s "$work/D/postProcessing/bubbles/$stoppedD/interface.vtp" ] || fail "D: no postProcessing/bubbles/$stoppedD/interface.vtp at the writeNow stop"
grep -q "and stopAt: endTime in system/controlDict" "$work/D/log.1" || fail "D: the stop hint does not name stopAt: endTime"
# a restart with the writeNow left in controlDict is refused before it changes anything
set_entry "$work/D" startFrom latestTime
mmpsSolver -case "$work/D" > "$work/D/log.refused" 2>&1 && fail "D: a start with stopAt writeNow left in controlDict ran"
grep -q "stopAt.*set stopAt: endTime to run" "$work/D/log.refused" || fail "D: the stopAt writeNow refusal does not say what to do"
set_entry "$work/D" stopAt endTime
mmpsSolver -case "$work/D" > "$work/D/log.2" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "kernel" "$work/D/log.2" 2>/dev/null && break; sleep 0.05; done
set_entry "$work/D" writeInterval 0.05
set_entry "$work/D" endTime 0.25
wait $pid || fail "D: the run with the endTime edit failed"
grep -q "endTime 0.4 -> 0.25" "$work/D/log.2" || fail "D: the endTime edit was not logged"
last=$(ls "$work/D" | grep -E '^[0-9.e-]+$' | sort -g | tail -1)
[ "$last" = "0.25" ] || fail "D: the run ended at $last, expected the edited endTime 0.25"
grep -q "writeInterval 0.1 -> 0.05" "$work/D/log.2" || fail "D: the writeInterval edit was not logged"
[ -f "$work/D/0.15/particles.vtu" ] && [ -f "$work/D/0.2/particles.vtu" ] || fail "D: no 0.15/ and 0.2/ after writeInterval 0.05"

# E: an incomplete latest time directory is skipped with a message
cp -r "$work/B" "$work/E"
mkdir -p "$work/E/0.45/uniform"; : > "$work/E/0.45/particles.vtu.tmp"
set_entry "$work/E" endTime 0.5
mmpsSolver -case "$work/E" > "$work/E/log.3" 2>&1 || fail "E: restart beside an incomplete directory failed"
grep -q "skipping the incomplete time directory 0.45/" "$work/E/log.3" || fail "E: the incomplete directory was not reported"
grep -q "start    t = 0.4 " "$work/E/log.3" || fail "E: did not restart from 0.4"

# F: implicit viscosity (viscosity.pressurePredictor on, its default), uninterrupted against a restart at t = 0.1
cp -r "$base" "$work/F_A"
mmpsDictionary -case "$work/F_A" system/mpsSchemes -entry viscosity/scheme -set implicit > /dev/null
cp -r "$work/F_A" "$work/F_B"
mmpsSolver -case "$work/F_A" > "$work/F_A/log.mmpsSolver" 2>&1 || fail "F: uninterrupted implicit run failed"
grep -q "with the previous step's pressure acceleration" "$work/F_A/log.mmpsSolver" || fail "F: the log does not list the pressure predictor"
set_entry "$work/F_B" endTime 0.1
mmpsSolver -case "$work/F_B" > "$work/F_B/log.1" 2>&1 || fail "F: first leg failed"
set_entry "$work/F_B" endTime 0.4
set_entry "$work/F_B" startFrom latestTime
mmpsSolver -case "$work/F_B" > "$work/F_B/log.2" 2>&1 || fail "F: restart failed"
grep -q "has no pressureAcceleration" "$work/F_B/log.2" && fail "F: the restart did not find pressureAcceleration in 0.1/particles.vtu"
python3 "$work/compare.py" "$work/F_A" "$work/F_B" | sed 's/^/F (implicit) restart against uninterrupted: /'
[ "${PIPESTATUS[0]}" -eq 0 ] || fail "F: the implicit restart differs"

# G: generating again in a case that has run replaces 0/ whole: the solver's run state in 0/uniform (the rest
# pressure of restState: equilibrium) goes with the particles it belonged to, and the next run starts afresh
cp -r "$work/A" "$work/G"
[ -f "$work/G/0/uniform/time" ] || fail "G: the first run wrote no run state into 0/ (the test needs restState: equilibrium)"
mmpsGenerate -case "$work/G" > "$work/G/log.mmpsGenerate" 2>&1 || fail "G: generating again failed"
[ -e "$work/G/0/uniform" ] && fail "G: generating again left the old run state in 0/uniform"
grep -q "later time director.* are from a run of the particles replaced now" "$work/G/log.mmpsGenerate" ||
  fail "G: generating again did not warn of the run's later time directories"
set_entry "$work/G" endTime 0.01
mmpsSolver -case "$work/G" > "$work/G/log.2" 2>&1 || fail "G: the run after generating again failed: $(tail -1 "$work/G/log.2")"

# I: mpsSolution pressure.initialGuess: extrapolated, whose CG start takes the last two PPE solutions from step to step
# (the point arrays ppeSolution and ppeSolutionBefore of particles.vtu): a restart at a write time reproduces it
for c in I_A I_B; do
  cp -r "$base" "$work/$c"
  mmpsDictionary -case "$work/$c" system/mpsSolution -entry pressure/initialGuess -set extrapolated > /dev/null
done
mmpsSolver -case "$work/I_A" > "$work/I_A/log.mmpsSolver" 2>&1 || fail "I: uninterrupted run failed"
set_entry "$work/I_B" endTime 0.1
mmpsSolver -case "$work/I_B" > "$work/I_B/log.1" 2>&1 || fail "I: first leg failed"
set_entry "$work/I_B" endTime 0.4
set_entry "$work/I_B" startFrom latestTime
mmpsSolver -case "$work/I_B" > "$work/I_B/log.2" 2>&1 || fail "I: restart failed"
python3 -c "import meshio, sys; sys.exit(0 if 'ppeSolutionBefore' in meshio.read('$work/I_B/0.1/particles.vtu').point_data else 1)" \
  || fail "I: 0.1/particles.vtu has no ppeSolutionBefore"
python3 "$work/compare.py" "$work/I_A" "$work/I_B" | sed 's/^/I (extrapolated CG start) restart against uninterrupted: /'
[ "${PIPESTATUS[0]}" -eq 0 ] || fail "I: the restart with the extrapolated CG start differs"

# H: a free-surface case (damBreak2D at a/20) stopped at write times that the steps reach by adding writeInterval,
# whose sum differs from a recomputed k * writeInterval in the last bit: the restart heads for the same write time
# (RunState nextWrite), or the steps landing on it part from the uninterrupted run (found at 0.1, 0.2 and 0.4)
cp -r "$root/caseTemplates/damBreak2D" "$work/H"
mmpsDictionary -case "$work/H" system/generateDict -entry spacing -set 0.0073 > /dev/null
set_entry "$work/H" endTime 0.4
set_entry "$work/H" writeInterval 0.02
mmpsGenerate -case "$work/H" > /dev/null || fail "H: generate"
cp -r "$work/H" "$work/H_A"
mmpsSolver -case "$work/H_A" > "$work/H_A/log.mmpsSolver" 2>&1 || fail "H: uninterrupted run failed"
for stop in 0.1 0.2; do
  c="$work/H_$stop"; cp -r "$work/H" "$c"
  set_entry "$c" endTime "$stop"
  mmpsSolver -case "$c" > "$c/log.1" 2>&1 || fail "H: first leg to $stop failed"
  set_entry "$c" endTime 0.4
  set_entry "$c" startFrom latestTime
  mmpsSolver -case "$c" > "$c/log.2" 2>&1 || fail "H: restart from $stop failed"
  cmp -s "$work/H_A/0.4/particles.vtu" "$c/0.4/particles.vtu" && cmp -s "$work/H_A/postProcessing/stability.csv" "$c/postProcessing/stability.csv" \
    && echo "H (damBreak2D) restart from $stop against uninterrupted: identical" || fail "H: the restart from $stop differs"
done

# J: a restart from an earlier startTime supersedes what the run before it computed after it: the later time
# directories are moved aside (T.superseded/), and the in-run records keep their dropped rows in NAME.csv.superseded
cp -r "$work/A" "$work/J"
set_entry "$work/J" startFrom startTime
set_entry "$work/J" startTime 0.2
set_entry "$work/J" endTime 0.3
mmpsSolver -case "$work/J" > "$work/J/log.2" 2>&1 || fail "J: the restart from 0.2 failed: $(tail -1 "$work/J/log.2")"
[ -f "$work/J/0.4.superseded/particles.vtu" ] || fail "J: 0.4/ was not moved aside as 0.4.superseded/"
for f in stability.csv bubbles.csv; do
  cmp -s "$work/A/postProcessing/$f" "$work/J/postProcessing/$f.superseded" ||
    fail "J: postProcessing/$f.superseded is not the record of the run before the restart"
done
grep -q "kept stability.csv as it was in stability.csv.superseded" "$work/J/log.2" || fail "J: the log does not say where the dropped rows are"

# K: a second run from 0 of a case whose first run wrote its start state (0/uniform/time of step 0, the rest
# pressure of restState: equilibrium) is a first start again: it takes an edited gravity (the sound speeds follow
# it) and its energy function takes its own E_0 (a restored unset E_0 made every dissipation rate nan)
cp -r "$base" "$work/K"
set_entry "$work/K" endTime 0.02
set_entry "$work/K" writeInterval 0.01
printf '  energy: {type: energy, interval: 0.01}\n' >> "$work/K/system/controlDict"
mmpsSolver -case "$work/K" > "$work/K/log.1" 2>&1 || fail "K: first run failed"
grep -q "^step: 0$" "$work/K/0/uniform/time" || fail "K: the first run wrote no start state of step 0 in 0/"
mmpsDictionary -case "$work/K" constant/physicalProperties -entry gravity -set '[0, -1.96]' > /dev/null
mmpsSolver -case "$work/K" > "$work/K/log.2" 2>&1 || fail "K: second run failed"
speed() { grep -o "phase liquid is compressible (Eq. 11) with sound speed [0-9.]*" "$1" | awk '{print $NF}'; }
[ -n "$(speed "$work/K/log.1")" ] && [ "$(speed "$work/K/log.1")" != "$(speed "$work/K/log.2")" ] ||
  fail "K: the second run kept the first run's sound speed ($(speed "$work/K/log.2")) after gravity changed"
grep -q "restart at step" "$work/K/log.2" && fail "K: the second run from 0 was taken as a restart"
grep -qi nan "$work/K/postProcessing/energy.csv" && fail "K: energy.csv holds nan after the second run"
echo "K (a second first start from 0): sound speed $(speed "$work/K/log.1") -> $(speed "$work/K/log.2") m/s, $(grep -ci nan "$work/K/postProcessing/energy.csv") nan in energy.csv"

echo "$fails failures"
[ $fails -eq 0 ]
