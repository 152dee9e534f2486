#!/usr/bin/env bash
# Error against run time of squareDroplet2D: the template's Allrun at each spacing, one after the other.
# Writes spacing,particles,steps,wall_time_s,cpu_time_s,jump,theory,rel_error,circularity as CSV and a log-log PNG
# of |error| against the solver wall time.
#   bench/squareDropletConvergence.sh [SPACINGS="0.04 0.03 0.02"] [OUT=bench/results/squareDropletConvergence.csv]
# Needs a build (./Alltest or ./Allrun). Not part of ctest: benchmarks are not tests. Run nothing else meanwhile:
# two solvers sharing the 2 cores slow each other down by far more than 2x.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
spacings="${1:-0.04 0.03 0.02}"
out="${2:-$root/bench/results/squareDropletConvergence.csv}"
. "$root/etc/bashrc"
export MMPS_ROOT="$root"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$(dirname "$out")"
echo "spacing,particles,steps,wall_time_s,cpu_time_s,jump,theory,rel_error,circularity" > "$out"
for spacing in $spacings; do
  c="$work/sd_$spacing"
  cp -r "$root/caseTemplates/squareDroplet2D" "$c"
  mmpsDictionary -case "$c" system/generateDict -entry spacing -set "$spacing"
  # CPU time of the whole Allrun (user + system of all threads), from bash's times
  start=$(date +%s.%N)
  ( "$c/Allrun" > "$c/log.Allrun" 2>&1; times > "$c/times.txt" )
  IFS=, read -r particles _ steps wall _ < <(tail -n 1 "$c/postProcessing/solverPerformance.csv")
  cpu=$(awk 'NR==2 {split($1,u,"m"); split($2,s,"m"); print u[1]*60+u[2]+s[1]*60+s[2]}' "$c/times.txt" | tr -d s)
  python3 - "$c" "$spacing" "$particles" "$steps" "$wall" "$cpu" >> "$out" <<'PY'
import csv, sys
case, spacing, particles, steps, wall, cpu = sys.argv[1:]
rows = {r["quantity"]: r for r in csv.DictReader(open(f"{case}/postProcessing/validation.csv"))}
j = rows["pressure_jump"]
print(",".join([spacing, particles, steps, wall, cpu, j["value"], j["reference"], j["rel_error"], rows["circularity"]["value"]]))
PY
  tail -n 1 "$out"
done
python3 - "$out" <<'PY'
import sys, numpy as np
import matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot as plt, matplotlib.ticker
d = np.atleast_1d(np.genfromtxt(sys.argv[1], delimiter=",", names=True))
fig, ax = plt.subplots(figsize=(5, 4))
ax.loglog(d["wall_time_s"], np.abs(d["rel_error"]), "o-")
for r in d:
    ax.annotate(f"l0 = {r['spacing']:g}", (r["wall_time_s"], abs(r["rel_error"])), textcoords="offset points", xytext=(5, 5))
ax.set_xlabel("solver wall time on 2 cores [s]"), ax.set_ylabel("|pressure jump error| against Laplace")
ax.set_title("squareDroplet2D: error against run time"), ax.grid(alpha=0.3, which="both")
ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter()); ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
ax.set_xticks(d["wall_time_s"]); ax.set_xticklabels([f"{w:.0f}" for w in d["wall_time_s"]])
ax.set_yticks(np.abs(d["rel_error"])); ax.set_yticklabels([f"{100 * abs(e):.1f} %" for e in d["rel_error"]])
fig.tight_layout(); fig.savefig(sys.argv[1].replace(".csv", ".png"), dpi=110)
print("written", sys.argv[1].replace(".csv", ".png"))
PY
{ command -v column >/dev/null && column -s, -t || tr , "\t"; } < "$out"
