#!/usr/bin/env python3
"""Bubble swarm (paper section 3.5): energy dissipation rate, bubble count and density profile of one run, or the
dissipation rates of several runs (Bond numbers) in one plot (the paper's Fig. 31).

One case, 2D or 3D: reads postProcessing/energy.csv (the energy function object or mmpsEnergy: R_ED of
Eq. (27)), bubbles.csv (bubbles of the lighter phase; with -layer only those whose centroid lies under the height
given, the lower side of a top layer of the lighter fluid; satellites smaller than 5 % of the mean initial bubble
are not counted), densityProfile.csv (mmpsDensityProfile at two or more times) and stability.csv (the phase
volumes of every step). Writes swarm.csv (time, bubbles, their total volume), swarm_energy.png,
swarm_bubbles.png, swarm_density.png (the profile at every time in densityProfile.csv), swarm_snapshots.png (3D:
the section z = mid-depth under the projection of every bubble particle) and validation.csv (dissipation_rate_end,
bubbles_start against -bubbles, bubbles_end, the rms distance of the first and last density profiles from the
separated one, bubble_volume_change (the counted bubbles' total volume, last sample against the first),
volume_change_<phase> (the change of largest size in stability.csv over the run, signed) and particles_lost (fluid particles of the first
written time missing from the last)).

Several cases: -compare DIR1,DIR2,... plots their R_ED(t) in one figure (swarm_dissipation_compare.png in the
first case, or -out FILE) and says whether the rates are ordered as in Fig. 31 (lower Bond, faster dissipation).

Usage: bubbleSwarm.py -case DIR -bond BO [-bubbles N] [-layer 0.0181] [-snapshots 0,0.5,1,2]
       bubbleSwarm.py -compare DIR1,DIR2,DIR3 [-out FILE]
"""
import argparse
import os

import numpy as np

import mmpsPost as mp


def compare(cases, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    finals = []
    for c in cases:
        e = mp.read_post_csv(c, "energy.csv")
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
    p.add_argument("-layer", type=float, help="height of the heavy layer's top (m); bubbles above it are not "
                                              "counted (default: every bubble counts)")
    p.add_argument("-bubbles", type=int, help="bubbles at the start (the lattice's count), the reference of bubbles_start")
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
    e = mp.read_post_csv(a.case, "energy.csv")
    b = mp.read_post_csv(a.case, "bubbles.csv")
    prof = mp.read_post_csv(a.case, "densityProfile.csv")
    times = np.unique(b["time"])
    below = b["y"] < a.layer if a.layer is not None else np.ones(len(b), bool)
    first = b[(b["time"] == times[0]) & below]
    small = 0.05 * np.mean(first["volume"]) if len(first) else 0
    counted = [(b["time"] == t) & below & (b["volume"] >= small) for t in times]
    counts = [int(np.count_nonzero(m)) for m in counted]
    volumes = [float(b["volume"][m].sum()) for m in counted]
    mp.write_csv(os.path.join(out, "swarm.csv"), ("time", "bubbles", "volume"), zip(times, counts, volumes))
    pt = np.unique(prof["time"])
    p0, p1 = prof[prof["time"] == pt[0]], prof[prof["time"] == pt[-1]]
    ok0, ok1 = np.isfinite(p0["density"]), np.isfinite(p1["density"])
    dist0 = float(np.sqrt(np.mean((p0["density"][ok0] - p0["separated"][ok0]) ** 2)))
    dist1 = float(np.sqrt(np.mean((p1["density"][ok1] - p1["separated"][ok1]) ** 2)))
    table = [("bond", a.bond, None, None),
             ("dissipation_rate_end", float(e["dissipation_rate_percent"][-1]), None, None),
             ("bubbles_start", counts[0], a.bubbles, None),
             ("bubbles_end", counts[-1], None, None),
             ("density_profile_rms_start", dist0, None, None),
             ("density_profile_rms_end", dist1, None, None),
             # with a light layer above, bubbles that reach it join it: their volume leaves the count, which is then
             # no conservation measure (no reference; the phase's own is volume_change_<phase> below)
             ("bubble_volume_change", volumes[-1] / volumes[0] - 1 if volumes[0] > 0 else None,
              None if a.layer is not None else 0.0, None)]
    stab = mp.read_post_csv(a.case, "stability.csv")
    for c in stab.dtype.names:
        if c.startswith("volume_change_"):
            # the change of largest size, with its sign (the log's closing line gives it so: light -2.59 %)
            col = np.atleast_1d(stab[c])
            table.append((c, float(col[np.argmax(np.abs(col))]), 0.0, None))
    written = mp.list_times(a.case)
    ids = [mp.read_time(a.case, written[k][1]) for k in (0, -1)]
    fluid_ids = [set(d["id"][d["kind"] == mp.KIND_FLUID].tolist()) for d in ids]
    table.append(("particles_lost", len(fluid_ids[0] - fluid_ids[1]), 0, None))
    dim = mp.dimension(ids[0]["points"])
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
    ax.set_xlabel("t [s]"), ax.set_ylabel("bubbles" + (" below the top layer" if a.layer is not None else ""))
    ax.grid(alpha=0.3)
    ax.set_title(f"Bubble swarm, Bo = {a.bond:g}: bubble count")
    fig.tight_layout(), fig.savefig(os.path.join(out, "swarm_bubbles.png"), dpi=110), plt.close(fig)
    # The profile at every time in densityProfile.csv (left) and as a map of height against time (right).
    fig, (ax, am) = plt.subplots(1, 2, figsize=(8, 5), gridspec_kw={"width_ratios": [1, 1.3]})
    colours = plt.cm.autumn_r(np.linspace(0.15, 1.0, len(pt)))
    for k, tp in enumerate(pt):
        pk = prof[prof["time"] == tp]
        last = k == len(pt) - 1
        ax.plot(pk["density"], pk["height"], color="0.6" if k == 0 else colours[k], lw=1.2 if k == 0 or last else 0.7,
                label=f"t = {tp:g}" if len(pt) <= 6 or k == 0 or last else None)
    ax.plot(p1["separated"], p1["height"], "k:", label="separated")
    ax.set_xlabel("mean density [kg/m^3]"), ax.set_ylabel("height [m]"), ax.grid(alpha=0.3), ax.legend(fontsize=8)
    ax.set_title("density profile (Fig. 26)", fontsize=10)
    heights = np.unique(prof["height"])
    grid = np.full((len(heights), len(pt)), np.nan)
    for k, tp in enumerate(pt):
        pk = prof[prof["time"] == tp]
        grid[np.searchsorted(heights, pk["height"]), k] = pk["density"]
    # Cells from each time halfway to its neighbours (the first and last end at the first and last times).
    t_edges = np.concatenate([pt[:1], 0.5 * (pt[1:] + pt[:-1]), pt[-1:] + (0 if len(pt) > 1 else 1e-3)])
    dh = np.diff(heights).min() if len(heights) > 1 else 1.0
    h_edges = np.concatenate([heights - 0.5 * dh, heights[-1:] + 0.5 * dh])
    m = am.pcolormesh(t_edges, h_edges, grid, shading="flat", cmap="viridis")
    fig.colorbar(m, ax=am, label="mean density [kg/m^3]")
    am.set_xlabel("t [s]"), am.set_ylabel("height [m]"), am.set_title("against time", fontsize=10)
    fig.tight_layout(), fig.savefig(os.path.join(out, "swarm_density.png"), dpi=110), plt.close(fig)
    want = [float(s) for s in a.snapshots.split(",") if s.strip()]
    mp.plot_phase_snapshots(a.case, want, os.path.join(out, "swarm_snapshots.png"), lambda ts: f"t = {ts:g} s",
                            panel=(3, 3.3) if dim == 2 else (1.6, 3.4), colour="tab:orange", dispersed_all=dim == 3)
    print(f"written {out}/swarm.csv, swarm_energy.png, swarm_bubbles.png, swarm_density.png, swarm_snapshots.png, validation.csv")


if __name__ == "__main__":
    mp.run_cli(main)
