#!/usr/bin/env bash
# The implicit viscosity's pressure predictor (mpsSchemes viscosity.pressurePredictor) on the Stokes drop of
# bench/stokesDrop.sh (the risingBubble2D box, a drop as viscous as the liquid, no surface tension, l0 = 0.05):
#  1  density ratio 0.9 (mu 100), where the explicit scheme runs at the same dt (the 2e-3 cap): the implicit step
#     must give the explicit one's rise velocity within 0.1 %. Measured: 0.00627188 against 0.00627191 (5e-6);
#     without the predictor 0.00634958 (+1.2 %), the splitting error.
#  2  density ratio 10 (mu 300, drop rho 100), implicit at dt = 2e-3: within 8 % of the Stokes reference
#     (U = 0.005605 drho / mu). Measured +5.9 %; without the predictor +17.4 %. What is left is the step's time
#     error at the deltaT cap (the explicit scheme, at its viscous limit of 8e-5, gives -4.5 %, and so does the
#     implicit one at that dt: -4.7 %); the limit is a guard against the splitting error's return. These numbers are
#     from gamma = 0.01; with the template's densityRelaxationTime 0.04 s (gamma 0.05 at dt = 2e-3, 2026-12-18):
#     0.9 implicit and explicit the same to 6 digits (0.00621839), ratio 10 +5.2 %.
#   stokesDrop.sh SOURCE_ROOT WORK_DIR
set -uo pipefail
root="$1"; work="$2/stokesDrop"
rm -rf "$work"; mkdir -p "$work"
export OMP_NUM_THREADS=1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
"$root/bench/stokesDrop.sh" "900:100" 0.05 "implicit explicit" "$work/ratio09.csv" || fail "density ratio 0.9 runs"
"$root/bench/stokesDrop.sh" "100:300" 0.05 implicit "$work/ratio10.csv" || fail "density ratio 10 run"
# drop_density,mu,viscosity,spacing,particles,steps,wall_time_s,u_drop,u_stokes,rel_error
u() { awk -F, -v s="$2" 'NR > 1 && $3 == s { print $8 }' "$1"; }
ui=$(u "$work/ratio09.csv" implicit); ue=$(u "$work/ratio09.csv" explicit)
if [ -n "$ui" ] && [ -n "$ue" ]; then
  awk -v a="$ui" -v b="$ue" 'BEGIN { d = (a - b) / b; printf "density ratio 0.9: implicit %s, explicit %s, relative difference %.2e (limit 1e-3)\n", a, b, d; exit !(d <= 1e-3 && d >= -1e-3) }' \
    || fail "density ratio 0.9: the implicit step differs from the explicit one by more than 0.1 %"
else
  fail "density ratio 0.9: no rise velocity in $work/ratio09.csv"
fi
err=$(awk -F, 'NR > 1 && $3 == "implicit" { print $10 }' "$work/ratio10.csv")
if [ -n "$err" ]; then
  awk -v e="$err" 'BEGIN { printf "density ratio 10: implicit %+.1f %% against the Stokes reference (limit 8 %%)\n", 100 * e; exit !(e <= 0.08 && e >= -0.08) }' \
    || fail "density ratio 10: the implicit step misses the Stokes reference by more than 8 %"
else
  fail "density ratio 10: no rise velocity in $work/ratio10.csv"
fi
echo "$fails failures"
[ $fails -eq 0 ]
