// Multi-density model: the improved density smoothing of Eq. (3).
#pragma once
#include "operators/Kernel.hpp"
#include "operators/ParticleView.hpp"
#include "particles/ParticleSet.hpp"

namespace mmps {

// Eq. (3): <rho>_i = (rho_i W_self + sum_j rho_j W(r_ij, re)) / (W_self + sum_j W(r_ij, re)),
// over I = particle i itself (at W(0)) and its fluid neighbours (walls carry no phase and are left out). W_self amplifies the particle's own
// density and keeps the density jump sharp; it is given in units of n0 (mpsSchemes densitySmoothing.selfWeight).
// Far from an interface every rho_j equals rho_i and the result is rho_i exactly.
template <int D>
MMPS_HD double smoothedDensity(int i, const ParticleView<D>& p, const double* phaseRho, double re, double selfWeight) {
    double num = phaseRho[i] * selfWeight, den = selfWeight;
    p.grid.forEachNear(p.position, p.position[i], re, [&](int j, const Vec<D>&, double r) {
        if (p.kind[j] != fluidKind) return;  // j == i enters at r = 0
        const double w = kernelWeight(r, re);
        num += phaseRho[j] * w, den += w;
    });
    return den > 0 ? num / den : phaseRho[i];
}

} // namespace mmps
