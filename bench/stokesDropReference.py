#!/usr/bin/env python3
"""Reference for bench/stokesDrop.sh: the steady Stokes flow of a buoyant circular drop of the surrounding fluid's
viscosity in the risingBubble2D box (1 x 2, R = 0.25 at (0.5, 0.5), g = 0.98; no-slip top and bottom, free-slip
sides), by finite differences on the stream function: mu lap^2 psi = -g d(rho)/dx, psi = 0 on the walls,
dpsi/dn = 0 on the no-slip sides (ghost = +mirror), psi_nn = 0 on the free-slip ones (ghost = -mirror); the drop
an area fraction per node (8 x 8 subsamples). Prints the drop's area-mean vertical velocity. Stokes flow is linear:
the velocity is U = C drho / mu. Measured (grid W/n): n = 50, 100, 200: C = 0.00557769, 0.00559713, 0.00560319,
second-order extrapolation 0.005605 (m/s per (kg/m^3) / (Pa s)), the value stokesDrop.sh uses.

Usage: stokesDropReference.py N MU DRHO   (needs scipy; not part of ./Alltest)
"""
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl

W, H, xc, yc, R = 1.0, 2.0, 0.5, 0.5, 0.25
mu, g, drho = float(sys.argv[2]), 0.98, float(sys.argv[3])
n = int(sys.argv[1]); h = W / n; Nx, Ny = n, int(round(H / h))
ni, nj = Nx - 1, Ny - 1
idx = lambda i, j: (j - 1) * ni + (i - 1)
rows, cols, vals = [], [], []
def add(r, i, j, c):
    # map (i, j) with walls and ghosts; x sides free-slip (ghost = -mirror), y sides no-slip (ghost = +mirror)
    s = 1.0
    if i == 0 or i == Nx or j == 0 or j == Ny: return
    if i == -1: i, s = 1, -s
    if i == Nx + 1: i, s = Nx - 1, -s
    if j == -1: j = 1
    if j == Ny + 1: j = Ny - 1
    rows.append(r); cols.append(idx(i, j)); vals.append(s * c / h**4)
for j in range(1, Ny):
    for i in range(1, Nx):
        r = idx(i, j)
        add(r, i, j, 20)
        for di, dj in ((1,0),(-1,0),(0,1),(0,-1)): add(r, i+di, j+dj, -8)
        for di, dj in ((1,1),(1,-1),(-1,1),(-1,-1)): add(r, i+di, j+dj, 2)
        for di, dj in ((2,0),(-2,0),(0,2),(0,-2)): add(r, i+di, j+dj, 1)
A = sp.csr_matrix((vals, (rows, cols)), shape=(ni*nj, ni*nj))
# drop indicator: area fraction of the cell around each node (8x8 subsamples)
sub = (np.arange(8) + 0.5) / 8 - 0.5
x = np.arange(Nx + 1) * h; y = np.arange(Ny + 1) * h
X, Y = np.meshgrid(x, y)  # (Ny+1, Nx+1)
chi = np.zeros_like(X)
for a in sub:
    for b in sub:
        chi += ((X + a*h - xc)**2 + (Y + b*h - yc)**2 <= R*R)
chi /= 64
rho = -drho * chi  # rho - rho_l
drdx = np.zeros_like(rho); drdx[:, 1:-1] = (rho[:, 2:] - rho[:, :-2]) / (2*h)
b = (-g * drdx / mu)[1:Ny, 1:Nx].ravel()
psi = np.zeros((Ny + 1, Nx + 1)); psi[1:Ny, 1:Nx] = spl.spsolve(A.tocsc(), b).reshape(nj, ni)
v = np.zeros_like(psi); v[:, 1:-1] = -(psi[:, 2:] - psi[:, :-2]) / (2*h)
V = (chi * v).sum() / chi.sum()
print(f"n = {n}: drop velocity {V:.6g} m/s (area {chi.sum()*h*h:.5f}, pi R^2 {np.pi*R*R:.5f}), max v {v.max():.4g}")
