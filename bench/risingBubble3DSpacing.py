#!/usr/bin/env python3
"""risingBubble3D at several spacings against DROPS (Adelsberger et al. 2014, test case 2): the rise velocity's
peak, its time, the velocity at t = 0.1, 0.2, 0.3 and the L1 error of v_c(t) up to the end of the shortest run, as CSV, and
v_c(t) of every run over the three reference codes as PNG.

Each CASE is a risingBubble3D case that has run (postProcessing/bubbles.csv, solverPerformance.csv); its spacing comes
from system/generateDict. The quantities are those of utilities/python/risingBubble.py (the whole dispersed phase).

Usage: risingBubble3DSpacing.py -reference DIR -csv OUT.csv -png OUT.png CASE [CASE ...]
"""
import argparse
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "utilities", "python"))
import mmpsPost as mp  # noqa: E402
import risingBubble as rb  # noqa: E402


def spacing_of(case):
    with open(os.path.join(case, "system", "generateDict")) as f:
        m = re.search(r"^spacing:\s*([0-9.eE+-]+)", f.read(), re.M)
    if not m:
        raise SystemExit(f"{case}/system/generateDict: no spacing entry")
    return float(m.group(1))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-reference", required=True, help="directory of adelsberger3d_TC2_*_<code>.txt")
    p.add_argument("-csv", required=True)
    p.add_argument("-png", required=True)
    p.add_argument("cases", nargs="+")
    a = p.parse_args()
    refs = rb.read_references(a.reference, 3)
    t_ref, v_ref = refs["DROPS"]["velocity"]
    rows = []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, r in refs.items():
        ax.plot(*r["velocity"], "k" + {"DROPS": "-", "NaSt3D": "--", "OpenFOAM": ":"}[name], lw=1, label=name)
    runs = [(spacing_of(c), rb.read_bubbles(c, 3), c) for c in a.cases]
    common_end = min(d[-1, 0] for _, d, _ in runs)
    for l0, d, case in sorted(runs, key=lambda r: -r[0]):
        t, v = d[:, 0], d[:, 4]
        vmax, tmax = rb.peak(t, v, 0.0, min(t[-1], 1.0))
        at = {T: np.interp(T, t, v) / np.interp(T, t_ref, v_ref) - 1 if T <= t[-1] else float("nan") for T in (0.1, 0.2, 0.3)}
        rows.append((l0, 0.5 / l0, t[-1], vmax, vmax / rb.DROPS["v_max"] - 1, tmax, tmax / rb.DROPS["t_v_max"] - 1,
                     at[0.1], at[0.2], at[0.3], rb.relative_l1(t, v, t_ref, v_ref, common_end),
                     mp.read_solver_wall_time(case) or float("nan")))
        ax.plot(t, v, lw=1.5, label=f"l0 = {l0:g} (d/l0 = {0.5 / l0:.1f}): v_max {100 * rows[-1][4]:+.1f} %")
    ax.set_xlim(0, max(r[2] for r in rows)), ax.set_xlabel("t [s]"), ax.set_ylabel("rise velocity v_c [m/s]")
    ax.set_title("risingBubble3D (Adelsberger et al. 2014, case 2) at several spacings")
    ax.grid(alpha=0.3), ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout(), fig.savefig(a.png, dpi=120)
    with open(a.csv, "w") as f:
        f.write("spacing,d_over_l0,end_time,v_max,err_v_max,t_v_max,err_t_v_max,err_v_0.1,err_v_0.2,err_v_0.3,"
                f"v_c_L1_to_{common_end:g},wall_time_s\n")
        for r in rows:
            f.write(",".join(f"{x:.6g}" for x in r) + "\n")
    print(open(a.csv).read(), end="")


if __name__ == "__main__":
    main()
