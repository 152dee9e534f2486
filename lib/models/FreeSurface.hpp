// Free-surface detection: the particles on which the PPE imposes p = 0.
#pragma once
#include "core/Vec.hpp"

namespace mmps {

struct FreeSurfaceCriterion {
    double splashRatio;     // n* < splashRatio n0: surface, whatever the neighbours
    double densityRatio;    // n* < densityRatio n0 ...
    double neighbourRatio;  // ... and N < neighbourRatio N0: surface
};

// Mixed criterion (number density plus neighbour count, as in Zhang and Wan's IMPS):
// a low number density alone misflags interior particles in a compressed-then-expanded region,
// so between splashRatio and densityRatio the particle must also have few neighbours.
MMPS_HD bool isFreeSurface(double n, int neighbours, double n0, int neighbours0, const FreeSurfaceCriterion& c) {
    if (n < c.splashRatio * n0) return true;
    return n < c.densityRatio * n0 && double(neighbours) < c.neighbourRatio * double(neighbours0);
}

} // namespace mmps
