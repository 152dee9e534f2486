#!/usr/bin/env bash
# The PPE's preconditioner (mpsSolution pressure.preconditioner, pressure.ordering), side by side:
#   IC0                         incomplete Cholesky without fill on the particles' cell order (the templates' choice)
#   incompleteCholesky:natural  Eigen's incomplete Cholesky (with fill and a threshold), the particles' cell order
#   incompleteCholesky:AMD      the same on Eigen's default AMD ordering (mmps before 2026-12-18)
# on
#   risingBubble2D     the template at l0 = 0.025 (the ctest's spacing), to t = 0.3
#   hydrostaticTank2D  the template (l0 = 0.01), to t = 0.3
#   risingBubble3D     the template at l0 = 0.0625 (d/l0 = 8), to t = 0.15
# each REPEATS times (default 3), interleaved, one thread. Writes
#   case,preconditioner,repeat,steps,mean_ppe_iterations,wall_time_s,ppe_solve_s,check
# (check: the last row's largest particle speed of stability.csv; all solve to the same tolerance, so it agrees to
# about that tolerance) and prints each case's medians and their ratios to incompleteCholesky:AMD.
#   bench/pressurePreconditioner.sh [REPEATS=3] [OUT=bench/results/pressurePreconditioner.csv]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
repeats="${1:-3}"
out="${2:-$root/bench/results/pressurePreconditioner.csv}"
. "$root/etc/bashrc"
export OMP_NUM_THREADS=1
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$(dirname "$out")"
echo "case,preconditioner,repeat,steps,mean_ppe_iterations,wall_time_s,ppe_solve_s,check" > "$out"
setup() {  # setup TEMPLATE SPACING END DIR (SPACING - keeps the template's)
  cp -r "$root/caseTemplates/$1" "$4"
  [ "$2" = - ] || mmpsDictionary -case "$4" system/generateDict -entry spacing -set "$2" > /dev/null
  mmpsDictionary -case "$4" system/controlDict -entry endTime -set "$3" > /dev/null
  mmpsDictionary -case "$4" system/controlDict -entry writeInterval -set "$3" > /dev/null
  mmpsGenerate -case "$4" > "$4/log.mmpsGenerate"
}
cases="risingBubble2D:0.025:0.3 hydrostaticTank2D:-:0.3 risingBubble3D:0.0625:0.15"
for c in $cases; do
  IFS=: read -r name spacing end <<< "$c"
  setup "$name" "$spacing" "$end" "$work/$name"
done
for r in $(seq "$repeats"); do
  for c in $cases; do
    name="${c%%:*}"
    for variant in IC0 incompleteCholesky:natural incompleteCholesky:AMD; do
      pc="${variant%%:*}"; ordering="${variant#*:}"
      d="$work/${name}_${pc}_$ordering"
      rm -rf "$d"; cp -r "$work/$name" "$d"
      # the pressure block's (first) preconditioner line, and the ordering after it where there is one
      line="  preconditioner: $pc"; [ "$ordering" = "$pc" ] || line="$line\n  ordering: $ordering"
      sed -i "0,/^  preconditioner: .*/s//$line/" "$d/system/mpsSolution"
      grep -q "preconditioner: $pc" "$d/system/mpsSolution" || { echo "$d: no pressure preconditioner line"; exit 1; }
      mmpsSolver -case "$d" > "$d/log.mmpsSolver" 2>&1 || { echo "$name $variant: the run failed"; exit 1; }
      python3 - "$d" "$name" "$variant" "$r" <<'PY' | tee -a "$out"
import csv, sys
d, name, variant, r = sys.argv[1:]
perf = list(csv.DictReader(open(f"{d}/postProcessing/solverPerformance.csv")))[-1]
stab = list(csv.DictReader(open(f"{d}/postProcessing/stability.csv")))
wall = float(perf["wall_time_s"])
iters = sum(int(s["ppe_iterations"]) for s in stab) / len(stab)
print(f"{name},{variant},{r},{perf['steps']},{iters:.2f},{wall:.2f},{wall * float(perf['ppe_solve']):.2f},"
      f"{float(stab[-1]['max_speed']):.10g}")
PY
    done
  done
done
python3 - "$out" <<'PY'
import csv, sys, statistics, collections
t, it = collections.defaultdict(list), collections.defaultdict(list)
for r in csv.DictReader(open(sys.argv[1])):
    t[(r["case"], r["preconditioner"])].append(float(r["wall_time_s"]))
    it[(r["case"], r["preconditioner"])].append(float(r["mean_ppe_iterations"]))
base = "incompleteCholesky:AMD"
for case in sorted({c for c, _ in t}):
    ref = statistics.median(t[(case, base)])
    parts = [f"{v} {statistics.median(it[(case, v)]):.1f} it, {statistics.median(t[(case, v)]):.1f} s "
             f"({statistics.median(t[(case, v)]) / ref:.2f})" for v in ("IC0", "incompleteCholesky:natural", base)]
    print(f"{case}: PPE iterations, median wall time (ratio to {base}): " + "; ".join(parts))
PY
echo "written $out"
