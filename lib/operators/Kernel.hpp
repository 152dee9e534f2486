// The MPS weight function and the lattice constants n0 and lambda derived from it.
#pragma once
#include "core/Vec.hpp"

namespace mmps {

// Eq. (9): the non-singular kernel of Zhang and Wan (2012); finite at r = 0, zero from r_e on.
MMPS_HD double kernelWeight(double r, double re) {
    return r < re ? re / (0.85 * r + 0.15 * re) - 1.0 : 0.0;
}

// Constants of one kernel radius on the initial square/cubic lattice of spacing l0.
struct LatticeConstants {
    double re = 0;      // kernel radius (m)
    double n0 = 0;      // initial particle number density, sum of W over the full lattice
    double lambda = 0;  // Eq. (8): sum W r^2 / sum W
    int neighbours = 0; // N0: lattice sites within re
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
    });
    c.n0 = sumW;
    c.lambda = sumWr2 / sumW;
    return c;
}

} // namespace mmps
