// The MPS weight function and the lattice constants n0 and lambda derived from it.
#pragma once
#include "core/Vec.hpp"

namespace mmps {

// Eq. (9): the non-singular kernel of Zhang and Wan (2012); finite at r = 0, zero from r_e on.
MMPS_HD double kernelWeight(double r, double re) {
    return r < re ? re / (0.85 * r + 0.15 * re) - 1.0 : 0.0;
}

// The smooth kernel of mpsSchemes sourceKernel: wendland (not in the paper): Wendland's C2 shape
// (1 - q)^4 (1 + 4q), q = r/re, unnormalised (its lattice sum normalises it), and its slope dW/dr. Why: Eq. (9)
// is steep near r = 0, so where particles lose their lattice order at a fixed volume (around a rising bubble) its
// number density depends on the arrangement at a fixed volume and the PPE reads disorder as compression
// (doc/validation.md, "The PPE source's kernel"); this kernel's flat top keeps that dependence 100 times smaller
// (a hexagonal packing: +0.69 % with Eq. 9, -0.004 % with this one).
MMPS_HD double wendlandWeight(double r, double re) {
    const double q = r / re, s = 1.0 - q;
    return q < 1.0 ? s * s * s * s * (1.0 + 4.0 * q) : 0.0;
}
MMPS_HD double wendlandSlope(double r, double re) {
    const double q = r / re, s = 1.0 - q;
    return q < 1.0 ? -20.0 * q * s * s * s / re : 0.0;
}

// Constants of one kernel radius on the initial square/cubic lattice of spacing l0.
struct LatticeConstants {
    double re = 0;      // kernel radius (m)
    double n0 = 0;      // initial particle number density, sum of W over the full lattice
    double lambda = 0;  // Eq. (8): sum W r^2 / sum W
    int neighbours = 0; // N0: lattice sites within re
    double n0Wendland = 0;    // sum of wendlandWeight over the full lattice
    double kappaWendland = 0; // -(1/D) sum r dW/dr of wendlandWeight: the divergence's normalisation
};

// Calls f(r, r^2) for every lattice site within re of an interior particle (initial square/cubic lattice of
// spacing l0): the sums that normalise the operators.
template <class F>
void forEachLatticeNeighbour(int dimension, double spacing, double re, F&& f) {
    const int m = int(re / spacing) + 1;
    const int mz = dimension == 3 ? m : 0;
    for (int a = -m; a <= m; ++a)
        for (int b = -m; b <= m; ++b)
            for (int k = -mz; k <= mz; ++k) {
                if (a == 0 && b == 0 && k == 0) continue;
                const double r2 = spacing * spacing * double(a * a + b * b + k * k);
                const double r = sqrt(r2);
                if (r < re) f(r, r2);
            }
}

// Sums Eq. (9) and Eq. (8) over the lattice sites around an interior particle.
inline LatticeConstants latticeConstants(int dimension, double spacing, double re) {
    LatticeConstants c;
    c.re = re;
    double sumW = 0, sumWr2 = 0;
    forEachLatticeNeighbour(dimension, spacing, re, [&](double r, double r2) {
        const double w = kernelWeight(r, re);
        sumW += w, sumWr2 += w * r2;
        ++c.neighbours;
        c.n0Wendland += wendlandWeight(r, re);
        c.kappaWendland -= wendlandSlope(r, re) * r / double(dimension);
    });
    c.n0 = sumW;
    c.lambda = sumWr2 / sumW;
    return c;
}

} // namespace mmps
