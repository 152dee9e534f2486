#!/usr/bin/env python3
"""Rising-bubble benchmark (Hysing et al. 2009): compares postProcessing/bubbles.csv with the reference codes.

The benchmark quantities are taken over the whole dispersed phase, as Hysing defines them: centroid height and
mean rise velocity are particle means over every bubble, circularity is the perimeter of the circle of the total
area over the total perimeter. Writes postProcessing/risingBubble.csv (time,area,circularity,y_c,v_c),
postProcessing/validation.csv, risingBubble_{centroid,velocity,circularity}.png against each reference,
risingBubble_shape.png (the bubble at the last time over the reference outline) and risingBubble_snapshots.png.

Usage: risingBubble.py -case DIR -reference DIR [-snapshots 0,1,2,3]
"""
import argparse
import glob
import os
import re

import numpy as np

import mmpsPost as mp

# Published values (Hysing et al. 2009, table of case 2, finest levels; ../shared/reference/README.md).
TP2D = {"y_c_3": 1.1380, "v_max1": 0.2524, "t_v_max1": 0.733, "v_max2": 0.2434, "t_v_max2": 2.071}
CODES = {1: "TP2D", 2: "FreeLIFE", 3: "MooNMD"}


def read_bubbles(case):
    path = os.path.join(case, "postProcessing", "bubbles.csv")
    if not os.path.isfile(path):
        raise mp.PostError(f"{path}: not found; run mmpsBubbles, or the solver with the bubbles function object")
    data = np.genfromtxt(path, delimiter=",", names=True)
    data = np.atleast_1d(data)
    for c in ("time", "volume", "y", "v", "surface", "particles"):
        if c not in data.dtype.names:
            raise mp.PostError(f"{path}: column '{c}' missing")
    rows = []
    for t in np.unique(data["time"]):
        b = data[data["time"] == t]
        n = b["particles"].sum()
        area, perim = b["volume"].sum(), b["surface"].sum()
        circ = 2 * np.sqrt(np.pi * area) / perim if perim > 0 else np.nan
        rows.append((t, area, circ, (b["particles"] * b["y"]).sum() / n, (b["particles"] * b["v"]).sum() / n, len(b)))
    return np.array(rows)


def read_references(ref_dir):
    """{code name: array(time, area, circularity, y_c, v)} from the finest level of each code."""
    refs = {}
    for group, name in CODES.items():
        files = glob.glob(os.path.join(ref_dir, f"hysing_c2g{group}l*_featflow.txt"))
        levels = [(int(re.search(r"l(\d+)_featflow", f).group(1)), f) for f in files]
        if levels:
            refs[f"{name} L{max(levels)[0]}"] = np.loadtxt(max(levels)[1])
    if not refs:
        raise mp.PostError(f"{ref_dir}: no hysing_c2g*_featflow.txt reference files")
    return refs


def peak(t, v, lo, hi):
    """Largest value of v on [lo, hi] and its time, refined by a parabola through the three samples around it."""
    m = (t >= lo) & (t <= hi)
    if m.sum() < 3:
        return None, None
    idx = np.flatnonzero(m)
    k = idx[np.argmax(v[idx])]
    if 0 < k < len(t) - 1:
        a, b, c = np.polyfit(t[k - 1:k + 2], v[k - 1:k + 2], 2)
        if a < 0:
            tp = -b / (2 * a)
            if t[k - 1] <= tp <= t[k + 1]:
                return a * tp * tp + b * tp + c, tp
    return v[k], t[k]


def _trapezoid(y, x):
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def relative_l1(t, v, t_ref, v_ref, end):
    m = t <= end + 1e-9
    vr = np.interp(t[m], t_ref, v_ref)
    return _trapezoid(np.abs(v[m] - vr), t[m]) / _trapezoid(np.abs(vr), t[m])


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-case", default=".")
    p.add_argument("-reference", required=True, help="folder of the hysing2d-case2 reference files")
    p.add_argument("-snapshots", default="0,1,2,3", help="times of the particle snapshots (nearest written time)")
    a = p.parse_args()
    out = os.path.join(a.case, "postProcessing")
    series = read_bubbles(a.case)
    refs = read_references(a.reference)
    t, area, circ, yc, v_mean, count = series.T
    # The rise velocity compared is dy_c/dt (central differences of the sampled centroid): the particles' mean
    # velocity averaged over the sampling interval. The instantaneous particle mean (v_mean) carries the
    # step-to-step particle noise of the light phase (about +-0.02 m/s); both are written and plotted.
    vc = np.gradient(yc, t) if len(t) > 2 else v_mean
    series = np.column_stack([t, area, circ, yc, vc, count, v_mean])
    mp.write_csv(os.path.join(out, "risingBubble.csv"),
                 ("time", "area", "circularity", "y_c", "v_c", "bubbles", "v_particle_mean"), series.tolist())
    end = t[-1]
    tp2d = next(v for k, v in refs.items() if k.startswith("TP2D"))

    vmax1, tmax1 = peak(t, vc, 0.0, 1.4)
    vmax2, tmax2 = peak(t, vc, 1.4, 3.0)
    rows = []
    if end >= 3.0 - 1e-6:
        rows.append(("y_c_3", np.interp(3.0, t, yc), TP2D["y_c_3"], mp.rel_error(np.interp(3.0, t, yc), TP2D["y_c_3"])))
    else:
        print(f"warning: the run ends at t = {end:g}, before t = 3: no y_c(3)")
    y_end_ref = np.interp(end, tp2d[:, 0], tp2d[:, 3])
    rows.append(("y_c_end", yc[-1], y_end_ref, mp.rel_error(yc[-1], y_end_ref)))
    rows.append(("v_max1", vmax1, TP2D["v_max1"], mp.rel_error(vmax1, TP2D["v_max1"])))
    rows.append(("t_v_max1", tmax1, TP2D["t_v_max1"], mp.rel_error(tmax1, TP2D["t_v_max1"])))
    if end >= 2.5:
        rows.append(("v_max2", vmax2, TP2D["v_max2"], mp.rel_error(vmax2, TP2D["v_max2"])))
        rows.append(("t_v_max2", tmax2, TP2D["t_v_max2"], mp.rel_error(tmax2, TP2D["t_v_max2"])))
    rows.append(("v_c_L1", relative_l1(t, vc, tp2d[:, 0], tp2d[:, 4], end), 0.0, None))
    rows.append(("v_noise_rms", float(np.sqrt(np.mean((v_mean - vc) ** 2))), None, None))
    area_change = np.max(np.abs(area / area[0] - 1))
    rows.append(("area_change", area_change, 0.0, None))
    k = int(np.argmin(circ))
    circ_ref = np.interp(end, tp2d[:, 0], tp2d[:, 2])
    rows.append(("circularity_end", circ[-1], circ_ref, mp.rel_error(circ[-1], circ_ref)))
    rows.append(("circularity_min", circ[k], None, None))
    rows.append(("bubbles_end", count[-1], None, None))
    mp.write_validation(a.case, rows, mp.read_solver_wall_time(a.case))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    spacing = mp.estimate_spacing(mp.read_time(a.case, mp.list_times(a.case)[0][1])["points"])
    label = f"mmps, l0 = {spacing:.3g}"
    for col, name, what in ((3, "centroid", "centroid height y_c [m]"), (4, "velocity", "rise velocity v_c [m/s]"),
                            (2, "circularity", "circularity")):
        fig, ax = plt.subplots(figsize=(6, 4))
        for k_ref, r in refs.items():
            ax.plot(r[:, 0], r[:, col], lw=1, label=k_ref)
        if col == 4:
            ax.plot(t, v_mean, color="0.6", lw=0.6, label="mmps, particle mean (instantaneous)")
        ax.plot(t, series[:, col], "k-", lw=1.2, label=label + (", dy_c/dt" if col == 4 else ""))
        ax.set_xlabel("t [s]"), ax.set_ylabel(what), ax.legend(), ax.grid(alpha=0.3)
        ax.set_title(f"Hysing case 2: {what.split(' [')[0]}")
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"risingBubble_{name}.png"), dpi=110)
        plt.close(fig)

    times = mp.list_times(a.case)
    phase = None
    def gas_of(d):
        fl = d["kind"] == mp.KIND_FLUID
        ph = d["phase"][fl]
        light = np.bincount(ph).argmin() if phase is None else phase
        return d["points"][fl], ph == light
    # The last written time over the reference outlines of the codes that give one.
    tl, name_l = times[-1]
    d = mp.read_time(a.case, name_l)
    x, g = gas_of(d)
    fig, ax = plt.subplots(figsize=(4, 6))
    ax.scatter(x[g, 0], x[g, 1], s=2, c="tab:red", label=f"mmps gas particles, t = {tl:g}")
    for f in sorted(glob.glob(os.path.join(a.reference, "hysing_c2g*s_featflow_shape_t3.txt"))):
        seg = np.loadtxt(f)
        code = CODES[int(re.search(r"c2g(\d)", f).group(1))]
        xs = np.full((len(seg) // 2) * 3, np.nan)
        ys = xs.copy()
        xs[0::3], xs[1::3] = seg[0:len(seg) // 2 * 2:2, 0], seg[1:len(seg) // 2 * 2:2, 0]
        ys[0::3], ys[1::3] = seg[0:len(seg) // 2 * 2:2, 1], seg[1:len(seg) // 2 * 2:2, 1]
        ax.plot(xs, ys, lw=1, label=f"{code}, t = 3")
    ax.set_aspect("equal"), ax.set_xlim(0, 1), ax.set_ylim(0.5, 1.6), ax.legend(fontsize=7, loc="lower center")
    ax.set_title("bubble shape")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "risingBubble_shape.png"), dpi=110)
    plt.close(fig)
    # Snapshots laid out like the paper's Fig. 11.
    want = [float(s) for s in a.snapshots.split(",") if s.strip()]
    fig, axs = plt.subplots(1, len(want), figsize=(2.2 * len(want), 4.2), squeeze=False)
    for ax, tw in zip(axs[0], want):
        ts, name = min(times, key=lambda tn: abs(tn[0] - tw))
        d = mp.read_time(a.case, name)
        x, g = gas_of(d)
        ax.scatter(x[~g, 0], x[~g, 1], s=0.3, c="tab:blue")
        ax.scatter(x[g, 0], x[g, 1], s=0.3, c="tab:red")
        ax.set_aspect("equal"), ax.set_xlim(0, 1), ax.set_ylim(0, 2), ax.set_title(f"t = {ts:g}"), ax.set_xticks([])
    fig.tight_layout()
    fig.savefig(os.path.join(out, "risingBubble_snapshots.png"), dpi=110)
    plt.close(fig)
    print(f"written {out}/risingBubble.csv and risingBubble_*.png")


if __name__ == "__main__":
    mp.run_cli(main)
