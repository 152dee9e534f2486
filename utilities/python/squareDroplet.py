#!/usr/bin/env python3
"""Square droplet relaxing to a circle (2D) or sphere (3D) under surface tension, compared with Laplace's law.

The scene of Wen, Zhao & Wan (2021), section 3.1: fluid particles (kind 0) of phase -droplet-phase (the droplet)
in a box of other fluid phases (the surrounding fluid), walled by wall particles (kind 1). The droplet's radius R
comes from its volume, A = (number of droplet fluid particles) l0^D with l0 the nearest-neighbour spacing of the
fluid lattice at the first written time: R = sqrt(A/pi) in 2D, R = (3A/(4 pi))^(1/3) in 3D. Laplace's law gives the
pressure jump across the interface, sigma/R in 2D and 2 sigma/R in 3D.

The pressure jump is mmpsPressureJump's (postProcessing/pressureJump.csv, bubble 0 = the droplet; run it first):
inside and outside means away from the interface, theory from the radius of the droplet's measured area or volume.

Writes, all under postProcessing/:
 - pressureProfile.csv: x,p,theory_inside,theory_outside at the last time for the fluid particles within 0.6 l0 of
   the horizontal line through the droplet's centroid (its y; in 3D also its z), sorted by x, with theory_inside =
   p_outside + theory and theory_outside = p_outside (last-time values); pressureProfile.png plots them, the
   theory drawn as a step of width 2R about the droplet's centroid;
 - droplet_<time>.png for the written time nearest each of -pictures: the fluid particles coloured by phase (in 3D
   those of the slice |z - z_centre| < 0.6 l0);
 - validation.csv (with the solver's wall time): pressure_jump (last time, reference the Laplace jump),
   circularity (2D only, reference 1) and max_speed (largest fluid speed at the last time: the spurious currents
   once the droplet has settled; no reference). Circularity = 2 sqrt(pi A)/P, P being the length of the 0.5
   contour of the droplet indicator (1 on droplet particles, 0 on the others) interpolated onto a grid of spacing
   l0/2 by a Gaussian-weighted Shepard average (weight exp(-r^2/l0^2), cut off at 3 l0) of the fluid particles.
Judging the rows is the ctest script's task (checkValidation.py), so this exits 0 whenever the data could be read.

Usage: squareDroplet.py -case DIR -sigma 1 [-droplet-phase 1] [-pictures 0,0.07,0.2,1]
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

import mmpsPost as mp

def box_of(d):
    """(lo, hi, source) of the box: the bounding box of the wall particles, else of all particles."""
    x, kind = d["points"], d["kind"]
    wall = kind == mp.KIND_WALL
    if wall.any():
        return x[wall].min(axis=0), x[wall].max(axis=0), "wall particles"
    return x.min(axis=0), x.max(axis=0), "all particles (no wall particles)"


def equivalent_radius(n_droplet, l0, dim):
    """Radius of the circle (2D) or sphere (3D) of volume n_droplet l0^D."""
    vol = n_droplet * l0 ** dim
    return math.sqrt(vol / math.pi) if dim == 2 else (3 * vol / (4 * math.pi)) ** (1 / 3)


def max_speed(d):
    """Largest fluid speed (NaN propagates: a broken run shows as NaN)."""
    speed = np.linalg.norm(d["velocity"][d["kind"] == mp.KIND_FLUID], axis=1)
    return float(np.max(speed)) if len(speed) else float("nan")


def circularity(d, droplet_phase, l0, n_drop):
    """2 sqrt(pi A)/P of a 2D droplet (see the module docstring); NaN when no contour can be drawn."""
    import contourpy

    fl = d["kind"] == mp.KIND_FLUID
    x, ind = d["points"][fl, :2], (d["phase"][fl] == droplet_phase).astype(float)
    if not np.isfinite(x).all() or not ind.any():
        return float("nan"), 0.0
    h, cut = l0 / 2, 3 * l0
    margin = 4 * l0
    g0 = x[ind > 0].min(axis=0) - margin
    nx, ny = (np.ceil((x[ind > 0].max(axis=0) + margin - g0) / h).astype(int) + 1)
    near = np.all((x > g0 - cut) & (x < g0 + h * np.array([nx - 1, ny - 1]) + cut), axis=1)
    x, ind = x[near], ind[near]
    num, den = np.zeros(nx * ny), np.zeros(nx * ny)
    base = np.floor((x - g0) / h).astype(int)
    reach = int(math.ceil(cut / h))
    for di in range(-reach, reach + 2):
        i = base[:, 0] + di
        for dj in range(-reach, reach + 2):
            j = base[:, 1] + dj
            r2 = (g0[0] + i * h - x[:, 0]) ** 2 + (g0[1] + j * h - x[:, 1]) ** 2
            ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny) & (r2 <= cut * cut)
            w = np.exp(-r2[ok] / (l0 * l0))
            node = j[ok] * nx + i[ok]
            num += np.bincount(node, weights=w * ind[ok], minlength=nx * ny)
            den += np.bincount(node, weights=w, minlength=nx * ny)
    f = np.divide(num, den, out=np.zeros_like(num), where=den > 1e-300).reshape(ny, nx)
    gen = contourpy.contour_generator(x=g0[0] + h * np.arange(nx), y=g0[1] + h * np.arange(ny), z=f,
                                      line_type="Separate")
    perimeter = 0.0
    for line in gen.lines(0.5):
        if len(line) > 1:
            perimeter += float(np.sum(np.linalg.norm(np.diff(line, axis=0), axis=1)))
    if perimeter <= 0:
        return float("nan"), 0.0
    return 2 * math.sqrt(math.pi * n_drop * l0 * l0) / perimeter, perimeter


# ---------------------------------------------------------------------------------------------------------- pictures
def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_droplet(path, d, t, droplet_phase, l0, dim, box):
    """Fluid particles coloured by phase (3D: the slice |z - z_centre| < 0.6 l0)."""
    plt = _plt()
    fl = d["kind"] == mp.KIND_FLUID
    x, ph = d["points"][fl], d["phase"][fl]
    lo, hi = box[0], box[1]
    if dim == 3:
        s = np.abs(x[:, 2] - 0.5 * (lo[2] + hi[2])) < 0.6 * l0
        x, ph = x[s], ph[s]
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    extent = float(max(hi[0] - lo[0], hi[1] - lo[1], l0))
    size = (0.9 * l0 / extent * 4.2 * 72) ** 2  # ~ touching markers on the ~4.2 in wide axes
    phases = sorted(set(int(p) for p in np.unique(ph))) if len(ph) else []
    colours = {droplet_phase: "tab:red"}
    others = iter(["tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:gray"])
    for p in phases:
        m = ph == p
        c = colours.get(p) or next(others, "black")
        ax.scatter(x[m, 0], x[m, 1], s=size, c=c, marker="o", linewidths=0,
                   label=f"phase {p}{' (droplet)' if p == droplet_phase else ''}")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(f"t = {t:g}" + (f", slice z = {0.5 * (lo[2] + hi[2]):g}" if dim == 3 else ""))
    if phases:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=len(phases), fontsize=8, frameon=False,
                  markerscale=max(0.2, min(1.0, 6.0 / math.sqrt(size))))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"written {path}")


def plot_profile(path, xs, p, p_out, jump_th, x_centre, radius, t):
    """Pressure along the centre line with Laplace's step, like Fig. 8b of Wen, Zhao & Wan (2021)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(xs, p, "o", ms=4, mfc="none", label="mmps fluid particles")
    if len(xs) and math.isfinite(p_out) and math.isfinite(jump_th):
        xa, xb = min(float(xs.min()), x_centre - radius), max(float(xs.max()), x_centre + radius)
        ax.plot([xa, x_centre - radius, x_centre - radius, x_centre + radius, x_centre + radius, xb],
                [p_out, p_out, p_out + jump_th, p_out + jump_th, p_out, p_out], "k-",
                label=r"Laplace: $p_{out} + \Delta p$ inside, $p_{out}$ outside")
    ax.set_xlabel("x")
    ax.set_ylabel("p")
    ax.set_title(f"Pressure on the centre line, t = {t:g}")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"written {path}")


def parse_times(text):
    try:
        return [float(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise mp.PostError(f"-pictures {text!r}: comma-separated times expected (e.g. 0,0.07,0.2,1)")


# ---------------------------------------------------------------------------------------------------------- CLI
def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-case", default=".", help="case directory (default: .)")
    p.add_argument("-sigma", type=float, required=True, help="surface tension coefficient")
    p.add_argument("-droplet-phase", type=int, default=1, help="phase index of the droplet (default 1)")
    p.add_argument("-pictures", default="0,0.07,0.2,1",
                   help="times of the droplet pictures, comma-separated; nearest written time (default 0,0.07,0.2,1)")
    a = p.parse_args()
    if not a.sigma >= 0:
        raise mp.PostError(f"-sigma {a.sigma}: a non-negative number expected")
    pictures = parse_times(a.pictures)

    times = mp.list_times(a.case)
    out_dir = os.path.join(a.case, "postProcessing")
    wanted = {}
    for tp in pictures:  # nearest written time to each requested one, each picture once
        i = int(np.argmin([abs(t - tp) for t, _ in times]))
        wanted[i] = True

    # The jump itself is mmpsPressureJump's (lib/postProcessing/FieldAnalysis): bubble 0 is the droplet.
    jump_file = os.path.join(out_dir, "pressureJump.csv")
    if not os.path.exists(jump_file):
        raise mp.PostError(f"{jump_file} not found; run mmpsPressureJump -case {a.case} -phase <droplet> first")
    jumps = {}
    for r in csv.DictReader(open(jump_file)):
        if int(r["bubble"]) == 0:
            jumps[float(r["time"])] = tuple(float(r[k]) for k in ("p_inside", "p_outside", "jump", "theory"))
    rows, last, geo = [], None, None
    for i, (t, name) in enumerate(times):
        d, src = mp.read_time(a.case, name), os.path.join(a.case, name, "particles.vtu")
        mp.require(d, "phase", "kind", "velocity", "pressure", where=f"{src}: ")
        d["time"] = t
        fl = d["kind"] == mp.KIND_FLUID
        if geo is None:  # geometry from the first time
            if not fl.any():
                raise mp.PostError(f"{src}: no fluid particles (kind 0)")
            if not np.any(d["phase"][fl] == a.droplet_phase):
                raise mp.PostError(f"{src}: no fluid particle of droplet phase {a.droplet_phase} "
                                   f"(phases: {', '.join(str(int(q)) for q in np.unique(d['phase'][fl]))})")
            if np.all(d["phase"][fl] == a.droplet_phase):
                raise mp.PostError(f"{src}: no surrounding fluid (every fluid particle is of phase {a.droplet_phase})")
            dim = mp.dimension(d["points"])
            l0 = mp.estimate_spacing(d["points"][fl])
            box = box_of(d)
            geo = (dim, l0, box)
            n0 = int(np.count_nonzero(d["phase"][fl] == a.droplet_phase))
            print(f"{dim}D, l0 = {l0:.6g}, box {np.array2string(box[0][:dim], precision=4)} .. "
                  f"{np.array2string(box[1][:dim], precision=4)} (from {box[2]}), {n0} droplet particles, "
                  f"R = {equivalent_radius(n0, l0, dim):.6g}")
        umax = max_speed(d)
        if t not in jumps:
            raise mp.PostError(f"{jump_file}: no row for t = {t:g} (bubble 0); run mmpsPressureJump -case {a.case}")
        p_in, p_out, jump, theory = jumps[t]
        rows.append((t, p_in, p_out, jump, theory, umax))
        if i in wanted:
            os.makedirs(out_dir, exist_ok=True)
            plot_droplet(os.path.join(out_dir, f"droplet_{t:.6g}.png"), d, t, a.droplet_phase, l0, dim, box)
        last = d
    print(f"pressure jumps from {jump_file} ({len(rows)} times)")

    # pressure along the centre line at the last time
    t_end, p_in, p_out, jump, theory, umax = rows[-1]
    if not np.isfinite(jump):
        print(f"warning: {jump_file} has no pressure jump at t = {t_end:g}: no droplet particle lies farther than the "
              "band from the interface (the droplet is too coarse for it; a finer spacing, or mmpsPressureJump -band 2)")
    fl = last["kind"] == mp.KIND_FLUID
    x, pr, ph = last["points"][fl], last["pressure"][fl], last["phase"][fl]
    drop = ph == a.droplet_phase
    # the horizontal line through the droplet's centroid (the box's centre when the droplet is gone)
    centre = x[drop].mean(axis=0) if drop.any() else 0.5 * (box[0] + box[1])[:x.shape[1]]
    on = np.abs(x[:, 1] - centre[1]) < 0.6 * l0
    if dim == 3:
        on &= np.abs(x[:, 2] - centre[2]) < 0.6 * l0
    order = np.argsort(x[on, 0])
    xs, ps = x[on, 0][order], pr[on][order]
    mp.write_csv(os.path.join(out_dir, "pressureProfile.csv"), ("x", "p", "theory_inside", "theory_outside"),
                 [(xi, pi, p_out + theory, p_out) for xi, pi in zip(xs, ps)])
    print(f"written {os.path.join(out_dir, 'pressureProfile.csv')} ({len(xs)} particles)")
    x_centre = float(centre[0])
    n_drop = int(np.count_nonzero(drop))
    radius = equivalent_radius(n_drop, l0, dim)
    plot_profile(os.path.join(out_dir, "pressureProfile.png"), xs, ps, p_out, theory, x_centre, radius, t_end)

    val = [("pressure_jump", jump, theory, mp.rel_error(jump, theory))]
    if dim == 2:
        c, perimeter = circularity(last, a.droplet_phase, l0, n_drop)
        print(f"t = {t_end:g}: R = {radius:.6g}, contour perimeter {perimeter:.6g} (circle: {2 * math.pi * radius:.6g})")
        val.append(("circularity", c, 1.0, mp.rel_error(c, 1.0)))
    val.append(("max_speed", umax, None, None))
    mp.write_validation(a.case, val, mp.read_solver_wall_time(a.case))


if __name__ == "__main__":
    mp.run_cli(main)
