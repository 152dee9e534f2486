#!/usr/bin/env python3
"""Bubble swarm (paper section 3.5): energy dissipation rate, bubble count and density profile of one run, or the
dissipation rates of several runs (Bond numbers) in one plot (the paper's Fig. 31).

One case: reads postProcessing/energy.csv (the energy function object or mmpsEnergy: R_ED of Eq. (27)),
bubbles.csv (bubbles of the lighter phase below the top layer: those whose centroid lies under the initial layer's
lower side; satellites smaller than 5 % of the mean initial bubble are not counted) and densityProfile.csv
(mmpsDensityProfile at the first and last times). Writes swarm_energy.png, swarm_bubbles.png,
swarm_density.png, swarm_snapshots.png and validation.csv (dissipation_rate_end, bubbles_start, bubbles_end and the
rms distance of the final density profile from the separated one, against the initial distance).

Several cases: -compare DIR1,DIR2,... plots their R_ED(t) in one figure (swarm_dissipation_compare.png in the
first case, or -out FILE) and says whether the rates are ordered as in Fig. 31 (lower Bond, faster dissipation).

Usage: bubbleSwarm.py -case DIR -bond BO [-layer 0.0181] [-snapshots 0,0.5,1,2]
       bubbleSwarm.py -compare DIR1,DIR2,DIR3 [-out FILE]
"""
import argparse
import os

import numpy as np

import mmpsPost as mp


def read(case, name):
    path = os.path.join(case, "postProcessing", name)
    if not os.path.isfile(path):
        raise mp.PostError(f"{path}: not found (see the template's Allrun for what writes it)")
    return np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))


def compare(cases, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    finals = []
    for c in cases:
        e = read(c, "energy.csv")
        bo = mp.read_validation(c).get("bond", (np.nan,))[0]
        ax.plot(e["time"], e["dissipation_rate_percent"], label=f"Bo = {bo:g}")
        finals.append((bo, float(e["dissipation_rate_percent"][-1]), c))
    ax.set_xlabel("t [s]"), ax.set_ylabel("R_ED [%] (Eq. 27)"), ax.grid(alpha=0.3), ax.legend()
    ax.set_title("Bubble swarm: energy dissipation rate")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    finals.sort()
    ordered = all(finals[k][1] <= finals[k + 1][1] for k in range(len(finals) - 1))
    for bo, r, c in finals:
        print(f"Bo = {bo:g}: R_ED(end) = {r:.3f} % ({c})")
    print(f"written {out}; {'ordered as in Fig. 31 (lower Bo dissipates faster)' if ordered else 'NOT ordered as in Fig. 31'}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-case", default=".")
    p.add_argument("-bond", type=float)
    p.add_argument("-layer", type=float, default=0.0181, help="height of the heavy layer's top (m)")
    p.add_argument("-snapshots", default="0,0.5,1,2")
    p.add_argument("-compare", help="comma-separated case directories")
    p.add_argument("-out")
    a = p.parse_args()
    if a.compare:
        cases = [c for c in a.compare.split(",") if c]
        compare(cases, a.out or os.path.join(cases[0], "postProcessing", "swarm_dissipation_compare.png"))
        return
    if a.bond is None:
        raise mp.PostError("-bond is required for one case (1.25, 12.5 or 125)")
    out = os.path.join(a.case, "postProcessing")
    e = read(a.case, "energy.csv")
    b = read(a.case, "bubbles.csv")
    prof = read(a.case, "densityProfile.csv")
    times = np.unique(b["time"])
    first = b[(b["time"] == times[0]) & (b["y"] < a.layer)]
    small = 0.05 * np.mean(first["volume"]) if len(first) else 0
    counts = [int(np.count_nonzero((b["time"] == t) & (b["y"] < a.layer) & (b["volume"] >= small))) for t in times]
    pt = np.unique(prof["time"])
    p0, p1 = prof[prof["time"] == pt[0]], prof[prof["time"] == pt[-1]]
    ok0, ok1 = np.isfinite(p0["density"]), np.isfinite(p1["density"])
    dist0 = float(np.sqrt(np.mean((p0["density"][ok0] - p0["separated"][ok0]) ** 2)))
    dist1 = float(np.sqrt(np.mean((p1["density"][ok1] - p1["separated"][ok1]) ** 2)))
    table = [("bond", a.bond, None, None),
             ("dissipation_rate_end", float(e["dissipation_rate_percent"][-1]), None, None),
             ("bubbles_start", counts[0], 36, None),
             ("bubbles_end", counts[-1], None, None),
             ("density_profile_rms_start", dist0, None, None),
             ("density_profile_rms_end", dist1, None, None)]
    mp.write_validation(a.case, table, mp.read_solver_wall_time(a.case))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(e["time"], e["dissipation_rate_percent"])
    ax.set_xlabel("t [s]"), ax.set_ylabel("R_ED [%] (Eq. 27)"), ax.grid(alpha=0.3)
    ax.set_title(f"Bubble swarm, Bo = {a.bond:g}: energy dissipation rate")
    fig.tight_layout(), fig.savefig(os.path.join(out, "swarm_energy.png"), dpi=110), plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(times, counts, drawstyle="steps-post")
    ax.set_xlabel("t [s]"), ax.set_ylabel("bubbles below the top layer"), ax.grid(alpha=0.3)
    ax.set_title(f"Bubble swarm, Bo = {a.bond:g}: bubble count")
    fig.tight_layout(), fig.savefig(os.path.join(out, "swarm_bubbles.png"), dpi=110), plt.close(fig)
    fig, ax = plt.subplots(figsize=(4, 5))
    ax.plot(p0["density"], p0["height"], color="0.6", label=f"t = {pt[0]:g}")
    ax.plot(p1["density"], p1["height"], color="tab:red", label=f"t = {pt[-1]:g}")
    ax.plot(p1["separated"], p1["height"], "k:", label="separated")
    ax.set_xlabel("mean density [kg/m^3]"), ax.set_ylabel("height [m]"), ax.grid(alpha=0.3), ax.legend(fontsize=8)
    ax.set_title("density profile (Fig. 26)")
    fig.tight_layout(), fig.savefig(os.path.join(out, "swarm_density.png"), dpi=110), plt.close(fig)
    want = [float(s) for s in a.snapshots.split(",") if s.strip()]
    mp.plot_phase_snapshots(a.case, want, os.path.join(out, "swarm_snapshots.png"), lambda ts: f"t = {ts:g} s",
                            panel=(3, 3.3), colour="tab:orange")
    print(f"written {out}/swarm_energy.png, swarm_bubbles.png, swarm_density.png, swarm_snapshots.png, validation.csv")


if __name__ == "__main__":
    mp.run_cli(main)
