#!/usr/bin/env bash
# Spurious currents around a bubble at rest: the risingBubble2D template with gravity off (d = 0.5 in the 1 x 2
# box, the liquid rho 1000, mu 10), for a set of bubble densities, bubble viscosities and surface tensions. Nothing
# should move: the largest particle speed u_max after the run, as the capillary number u_max mu_liquid / sigma,
# and the pressure jump against Laplace's sigma/R (mmpsPressureJump) measure how far the surface-tension force and
# the pressure gradient are from balancing. Writes
#   rho_gas,mu_gas,sigma,spacing,end_time,u_max,u_rms_gas,u_rms_liquid,capillary_number,jump,jump_error,wall_time_s
#   bench/spuriousCurrents.sh [CASES="1000:10:24.5 100:1:24.5 1:0.1:1.96 100:1:245"] [SPACING=0.025] [END=0.2] [OUT=bench/results/spuriousCurrents.csv]
# CASES are rho_gas:mu_gas:sigma; the defaults are density ratio 1 and 10 with Hysing case 1's sigma, case 2's
# bubble, and case 1's bubble with ten times the sigma. About a minute per case on 2 cores.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cases="${1:-1000:10:24.5 100:1:24.5 1:0.1:1.96 100:1:245}"
spacing="${2:-0.025}"
end="${3:-0.2}"
out="${4:-$root/bench/results/spuriousCurrents.csv}"
. "$root/etc/bashrc"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$(dirname "$out")"
echo "rho_gas,mu_gas,sigma,spacing,end_time,u_max,u_rms_gas,u_rms_liquid,capillary_number,jump,jump_error,wall_time_s" > "$out"
for spec in $cases; do
  IFS=: read -r rho mu sigma <<< "$spec"
  c="$work/bubble_${rho}_${mu}_${sigma}"
  cp -r "$root/caseTemplates/risingBubble2D" "$c"
  set_entry() { mmpsDictionary -case "$c" "$1" -entry "$2" -set "$3" > /dev/null; }
  set_entry system/generateDict spacing "$spacing"
  set_entry constant/physicalProperties gravity "[0, 0]"
  set_entry constant/physicalProperties phases/gas/rho "$rho"
  set_entry constant/physicalProperties phases/gas/mu "$mu"
  set_entry constant/physicalProperties surfaceTension/0/sigma "$sigma"
  set_entry system/controlDict endTime "$end"
  set_entry system/controlDict writeInterval "$end"
  if ! (mmpsGenerate -case "$c" > "$c/log.mmpsGenerate" 2>&1 && mmpsSolver -case "$c" > "$c/log.mmpsSolver" 2>&1 &&
        mmpsPressureJump -case "$c" -phase gas > "$c/log.mmpsPressureJump" 2>&1); then
    echo "$spec: the run failed: $(grep -h 'error' "$c"/log.* | tail -1 | cut -c1-160)"
    echo "$rho,$mu,$sigma,$spacing,$end,failed,,,,,," >> "$out"
    continue
  fi
  IFS=, read -r _ _ _ wall _ < <(tail -n 1 "$c/postProcessing/solverPerformance.csv")
  mu_liquid=$(mmpsDictionary -case "$c" constant/physicalProperties -entry phases/liquid/mu)
  python3 - "$c" "$rho" "$mu" "$sigma" "$spacing" "$end" "$wall" "$mu_liquid" >> "$out" <<'PY'
import csv, os, sys
import numpy as np
sys.path.insert(0, os.path.join(os.environ["MMPS_ROOT"], "utilities", "python"))
import mmpsPost as mp
case, rho, mu, sigma, spacing, end, wall, mu_liquid = sys.argv[1:]
times = mp.list_times(case)
d = mp.read_time(case, times[-1][1])
fluid = d["kind"] == mp.KIND_FLUID
speed = np.linalg.norm(d["velocity"][fluid], axis=1)
gas = d["phase"][fluid] == 1
jump = list(csv.DictReader(open(os.path.join(case, "postProcessing", "pressureJump.csv"))))[-1]
jump_error = float(jump["jump"]) / float(jump["theory"]) - 1
u_max = float(speed.max())
print(",".join(str(x) for x in (rho, mu, sigma, spacing, end, f"{u_max:.5f}", f"{np.sqrt(np.mean(speed[gas] ** 2)):.5f}",
      f"{np.sqrt(np.mean(speed[~gas] ** 2)):.5f}", f"{u_max * float(mu_liquid) / float(sigma):.5f}", jump["jump"], f"{jump_error:.4f}", wall)))
PY
  tail -n 1 "$out"
done
