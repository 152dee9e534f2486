#!/usr/bin/env python3
"""Taylor-Green vortex check: how fast the vortices decay against the exact solution, i.e. how much the scheme
dissipates on top of the fluid's viscosity.

The exact 2D solution in vortex cells of side L (free-slip walls on the cell edges) is
u = A(t) sin(k x') cos(k y'), v = -A(t) cos(k x') sin(k y'), k = pi / L, x' = x - x0, y' = y - y0, with
A(t) = U exp(-2 nu k^2 t). At every written time the fluid velocity is projected on that mode shape at the
particles' positions (least squares), which gives the measured amplitude A(t); the rest is the error field.
 - amplitude_end: A at the last time against U exp(-2 nu k^2 t_end);
 - effective_viscosity: nu_eff from a least-squares fit of ln A(t) = ln U - 2 nu_eff k^2 t over all times,
   against nu: nu_eff / nu - 1 is the scheme's share of the dissipation;
 - kinetic_energy_end: the fluid's mean 0.5 |u|^2 at the last time against the exact field's at the same positions;
 - velocity_error_end: rms |u - u_exact| over the exact amplitude at the last time (no reference);
 - particles_left_box: 1 if a fluid particle ever left the bounding box of the wall and dummy particles.
Rows go to postProcessing/validation.csv with the solver's wall time, the history to postProcessing/taylorGreen.csv
(t, A, A_exact, kinetic energy and its exact value, velocity error), and with -plot a PNG of A(t) / U against the
exact decay and of the particles coloured by speed at the last time.

Usage: taylorGreen.py -case DIR -U 1 -L 0.5 -nu 0.005 [-origin 0,0] [-plot out.png]
"""
import argparse
import math
import os

import numpy as np

import mmpsPost as mp


def mode(x, k, origin):
    """The unit-amplitude Taylor-Green velocity at positions x (N, >=2)."""
    X, Y = k * (x[:, 0] - origin[0]), k * (x[:, 1] - origin[1])
    return np.stack([np.sin(X) * np.cos(Y), -np.cos(X) * np.sin(Y)], axis=1)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("-case", default=".", help="case directory (default: .)")
    p.add_argument("-U", type=float, required=True, help="initial amplitude (m/s)")
    p.add_argument("-L", type=float, required=True, help="vortex cell side (m)")
    p.add_argument("-nu", type=float, required=True, help="kinematic viscosity (m^2/s)")
    p.add_argument("-origin", default="0,0", help="corner of the vortex cells, x0,y0 (default 0,0)")
    p.add_argument("-plot", help="write the decay and the last particle speeds to this PNG")
    a = p.parse_args()
    if not (a.U != 0 and a.L > 0 and a.nu > 0):
        raise mp.PostError(f"-U {a.U} -L {a.L} -nu {a.nu}: a non-zero U and positive L and nu expected")
    try:
        origin = [float(c) for c in a.origin.split(",")]
        assert len(origin) == 2
    except (ValueError, AssertionError):
        raise mp.PostError(f"-origin {a.origin}: two numbers x0,y0 expected")
    k = math.pi / a.L

    history, left, last = [], False, None
    for t, name in mp.list_times(a.case):
        d, src = mp.read_time(a.case, name), os.path.join(a.case, name, "particles.vtu")
        mp.require(d, "kind", "velocity", where=f"{src}: ")
        if mp.dimension(d["points"]) != 2:
            raise mp.PostError(f"{src}: a 2D case expected (the exact solution is the 2D vortex)")
        fl = d["kind"] == mp.KIND_FLUID
        if not fl.any():
            raise mp.PostError(f"{src}: no fluid particles")
        solid = d["points"][~fl]
        x, u = d["points"][fl][:, :2], d["velocity"][fl][:, :2]
        e = mode(x, k, origin)
        A = float(np.sum(u * e) / np.sum(e * e))
        A_exact = a.U * math.exp(-2 * a.nu * k * k * t)
        ke = float(np.mean(0.5 * np.sum(u * u, axis=1)))
        ke_exact = float(np.mean(0.5 * np.sum((A_exact * e) ** 2, axis=1)))
        err = float(np.sqrt(np.mean(np.sum((u - A_exact * e) ** 2, axis=1))) / abs(A_exact))
        if len(solid):
            left |= mp.outside_walls(x, solid)
        history.append((t, A, A_exact, ke, ke_exact, err))
        last = (x, u)
    if len(history) < 2:
        raise mp.PostError(f"{a.case}: at least two written times are needed to measure a decay")

    h = np.array(history)
    mp.write_csv(os.path.join(a.case, "postProcessing", "taylorGreen.csv"),
                 ("t", "amplitude", "amplitude_exact", "kinetic_energy", "kinetic_energy_exact", "velocity_error"), history)
    # ln(A/U) = -2 nu_eff k^2 t through the origin; a NaN or a sign change (A <= 0) propagates as NaN
    with np.errstate(invalid="ignore", divide="ignore"):
        lnA = np.log(h[:, 1] / a.U)
    nu_eff = float(-np.sum(lnA * h[:, 0]) / np.sum(h[:, 0] ** 2) / (2 * k * k))
    t_end, A_end, A_exact_end, ke_end, ke_exact_end, err_end = history[-1]
    print(f"t = {t_end:.6g}: A = {A_end:.6g} (exact {A_exact_end:.6g}), nu_eff = {nu_eff:.6g} (nu {a.nu:.6g})")
    rows = [("amplitude_end", A_end, A_exact_end, mp.rel_error(A_end, A_exact_end)),
            ("effective_viscosity", nu_eff, a.nu, mp.rel_error(nu_eff, a.nu)),
            ("kinetic_energy_end", ke_end, ke_exact_end, mp.rel_error(ke_end, ke_exact_end)),
            ("velocity_error_end", err_end, None, None),
            ("particles_left_box", int(left), 0, None)]
    mp.write_validation(a.case, rows, mp.read_solver_wall_time(a.case))

    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.4))
        ax.semilogy(h[:, 0], h[:, 2] / a.U, "k-", label=f"exact, nu = {a.nu:g}")
        ax.semilogy(h[:, 0], h[:, 1] / a.U, "o", ms=3, c="tab:red", label="mmps")
        ax.semilogy(h[:, 0], np.exp(-2 * nu_eff * k * k * h[:, 0]), "--", c="tab:red", lw=0.8,
                    label=f"fit, nu_eff = {nu_eff:.3g} ({nu_eff / a.nu - 1:+.0%})")
        ax.set_xlabel("t (s)"), ax.set_ylabel("A(t) / U"), ax.legend(), ax.grid(True, which="both", alpha=0.3)
        ax.set_title("Taylor-Green vortex: amplitude")
        x, u = last
        sc = bx.scatter(x[:, 0], x[:, 1], s=4, c=np.linalg.norm(u, axis=1), cmap="viridis")
        fig.colorbar(sc, ax=bx, label="|u| (m/s)")
        bx.set_aspect("equal"), bx.set_title(f"particles at t = {t_end:.3g} s")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)
        plt.close(fig)
        print(f"written {a.plot}")


if __name__ == "__main__":
    mp.run_cli(main)
