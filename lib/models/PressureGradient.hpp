// Pressure-gradient acceleration and the pairwise coefficients of the PPE.
#pragma once
#include "operators/Kernel.hpp"
#include "operators/ParticleView.hpp"
#include "particles/ParticleSet.hpp"

namespace mmps {

// Particles that carry pressure: fluid and wall (dummies only complete the number density).
MMPS_HD bool carriesPressure(int kind) { return kind != dummyKind; }

// P'_min of Eq. (12): the lowest pressure among particle i and its same-phase neighbours
// (wall particles count as same-phase: they bound every phase).
template <int D>
MMPS_HD double minimumNeighbourPressure(int i, const ParticleView<D>& p, double re) {
    double pmin = p.pressure[i];
    p.grid.forEachNear(p.position, p.position[i], re, [&](int j, const Vec<D>&, double) {
        if (!carriesPressure(p.kind[j])) return;
        if (p.kind[j] == fluidKind && p.phase[j] != p.phase[i]) return;
        pmin = p.pressure[j] < pmin ? p.pressure[j] : pmin;
    });
    return pmin;
}

// Eq. (12): the continuous-acceleration pressure gradient, -(1/rho) grad P, with the interparticle density
// 2/(rho_i + rho_j) and the particle-stabilising term (P_i - P'_min)/rho_i. Returns the acceleration.
template <int D>
MMPS_HD Vec<D> pressureAcceleration(int i, const ParticleView<D>& p, const MpsConstants& c, bool stabilisingTerm) {
    const double re = c.reG;
    const double pi = p.pressure[i], rhoi = p.rho[i];
    const double pmin = stabilisingTerm ? minimumNeighbourPressure(i, p, re) : pi;
    Vec<D> g = Vec<D>::zero();
    p.grid.forEachNear(p.position, p.position[i], re, [&](int j, const Vec<D>& d, double r) {
        if (j == i || !carriesPressure(p.kind[j]) || r <= 0) return;
        const double w = kernelWeight(r, re) / (r * r);
        g += d * ((2.0 * (p.pressure[j] - pi) / (rhoi + p.rho[j]) + (pi - pmin) / rhoi) * w);
    });
    return g * (-double(D) / c.n0G);
}

// Eq. (13): the off-diagonal weight of the PPE row of i for neighbour j,
// 2D/(n0 lambda) 2/(rho_i + rho_j) W(r_ij, r_e). Symmetric in i and j, so the matrix is symmetric.
template <int D>
MMPS_HD double ppeCoefficient(double r, double rhoi, double rhoj, const MpsConstants& c) {
    return (2.0 * D / (c.n0L * c.lambdaL)) * (2.0 / (rhoi + rhoj)) * kernelWeight(r, c.reL);
}

} // namespace mmps
