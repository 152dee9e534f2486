// Cell-list neighbour search. Particles are bucketed by cell (counting sort, O(N)); a query visits
// the 3^D cells around a point. The View is a plain struct of pointers, usable in host and device code.
#pragma once
#include "core/Vec.hpp"

#include <vector>

namespace mmps {

template <int D>
struct CellGridView {
    Vec<D> origin;        // lower corner of cell (0, 0, 0)
    double cellSize = 0;  // >= the largest kernel radius
    int dims[D];
    const int* cellStart = nullptr;   // size cells+1: particles of cell c are sorted[cellStart[c] .. cellStart[c+1])
    const int* sorted = nullptr;      // particle indices ordered by cell

    MMPS_HD int cellCoord(double x, int k) const {
        int c = int(floor((x - origin[k]) / cellSize));
        return c < 0 ? 0 : (c >= dims[k] ? dims[k] - 1 : c);
    }
    MMPS_HD int linear(const int* c) const {
        int l = c[D - 1];
        for (int k = D - 2; k >= 0; --k) l = l * dims[k] + c[k];
        return l;
    }

    // Calls f(j, x_j - x, |x_j - x|) for every particle j with |x_j - x| < radius (radius <= cellSize),
    // including the particle at x itself if there is one: callers skip j == i.
    template <class F>
    MMPS_HD void forEachNear(const Vec<D>* position, const Vec<D>& x, double radius, F&& f) const {
        int c0[D];
        for (int k = 0; k < D; ++k) c0[k] = cellCoord(x[k], k);
        const double r2max = radius * radius;
        int c[D];
        if constexpr (D == 2) {
            for (int b = -1; b <= 1; ++b) {
                c[1] = c0[1] + b;
                if (c[1] < 0 || c[1] >= dims[1]) continue;
                for (int a = -1; a <= 1; ++a) {
                    c[0] = c0[0] + a;
                    if (c[0] < 0 || c[0] >= dims[0]) continue;
                    visitCell(linear(c), position, x, r2max, f);
                }
            }
        } else {
            for (int e = -1; e <= 1; ++e) {
                c[2] = c0[2] + e;
                if (c[2] < 0 || c[2] >= dims[2]) continue;
                for (int b = -1; b <= 1; ++b) {
                    c[1] = c0[1] + b;
                    if (c[1] < 0 || c[1] >= dims[1]) continue;
                    for (int a = -1; a <= 1; ++a) {
                        c[0] = c0[0] + a;
                        if (c[0] < 0 || c[0] >= dims[0]) continue;
                        visitCell(linear(c), position, x, r2max, f);
                    }
                }
            }
        }
    }

private:
    template <class F>
    MMPS_HD void visitCell(int cell, const Vec<D>* position, const Vec<D>& x, double r2max, F& f) const {
        for (int s = cellStart[cell]; s < cellStart[cell + 1]; ++s) {
            const int j = sorted[s];
            const Vec<D> d = position[j] - x;
            const double r2 = norm2(d);
            if (r2 < r2max) f(j, d, sqrt(r2));
        }
    }
};

// Owns the cell arrays; rebuilt whenever positions change.
template <int D>
class CellGrid {
public:
    // The grid covers [lower, upper]; points outside are an error reported by build().
    CellGrid(const Vec<D>& lower, const Vec<D>& upper, double cellSize);

    // Buckets the particles; returns the index of the first particle outside the grid, or -1.
    int build(const std::vector<Vec<D>>& position);
    // Order of particles by cell, for reordering the particle arrays (cache locality).
    const std::vector<int>& cellOrder() const { return sorted_; }
    const CellGridView<D>& view() const { return view_; }
    bool contains(const Vec<D>& x) const;

private:
    CellGridView<D> view_;
    Vec<D> upper_;
    std::vector<int> cellStart_, sorted_, cellOf_;
};

extern template class CellGrid<2>;
extern template class CellGrid<3>;

} // namespace mmps
