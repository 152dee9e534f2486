#!/usr/bin/env python3
"""Pass/fail judgement of a run's postProcessing/stability.csv, called by the ctest `stability` tests.

Checks, each printed with PASS/FAIL and the measured number:
  - the run reached its end time (no NaN/Inf, no particle lost: either stops the solver), -end T;
  - the PPE converged in every step;
  - every phase's volume (sum of l0^D n0/n_i) stays within -volume (fraction) of its start;
  - the largest speed stays below -speed-factor times the physical bound written in the file (if given);
  - the smallest particle distance stays above -min-distance l0 (if given).
Without those two options the speed ratio, the smallest distance and the stranded count are reported only.
Usage: checkStability.py -case DIR -end T [-volume 0.02] [-speed-factor F] [-min-distance D]
"""
import argparse

import numpy as np

import mmpsPost as mp


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-case", default=".")
    p.add_argument("-end", type=float, required=True, help="the end time the run must reach")
    p.add_argument("-volume", type=float, default=0.02, help="largest relative volume change of any phase")
    p.add_argument("-speed-factor", type=float, default=None, help="largest speed / physical bound (default: report only)")
    p.add_argument("-min-distance", type=float, default=None, help="smallest particle distance / l0 (default: report only)")
    a = p.parse_args()
    d = mp.read_post_csv(a.case, "stability.csv")
    results = []
    results.append(("end time reached", d["time"].max(), f">= {a.end:g}", d["time"].max() >= a.end - 1e-9))
    failures = int(np.sum(d["ppe_converged"] == 0))
    results.append(("PPE not converged (steps)", failures, "== 0", failures == 0))
    for name in d.dtype.names:
        if name.startswith("volume_change_"):
            worst = float(np.max(np.abs(d[name])))
            results.append((f"volume change of {name[14:]}", worst, f"<= {a.volume:g}", worst <= a.volume))
    ratio = float(np.max(d["max_speed"] / np.maximum(d["speed_bound"], 1e-300)))
    results.append(("largest speed / bound", ratio, "(reported)" if a.speed_factor is None else f"<= {a.speed_factor:g}",
                    a.speed_factor is None or ratio <= a.speed_factor))
    dmin = float(np.min(d["min_distance_l0"]))
    results.append(("smallest distance / l0", dmin, "(reported)" if a.min_distance is None else f">= {a.min_distance:g}",
                    a.min_distance is None or dmin >= a.min_distance))
    results.append(("largest stranded count (reported)", int(np.max(d["stranded"])), "", True))
    ok = True
    for what, value, limit, passed in results:
        print(f"{'PASS' if passed else 'FAIL'}  {what}: {value:.6g} {limit}")
        ok &= bool(passed)
    return 0 if ok else 1


if __name__ == "__main__":
    mp.run_cli(main)
