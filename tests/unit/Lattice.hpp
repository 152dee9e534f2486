// A square/cubic lattice of particles with a neighbour grid and a ParticleView over it, for operator tests.
#pragma once
#include "neighbours/CellGrid.hpp"
#include "operators/ParticleView.hpp"
#include "particles/ParticleSet.hpp"

#include <memory>
#include <random>
#include <vector>

namespace mmps::test {

// A square/cubic lattice of m^D particles of spacing l0, optionally perturbed by `jitter` l0.
template <int D>
struct Lattice {
    std::vector<Vec<D>> x;
    std::vector<int> kind, phase;
    std::vector<double> rho, mu, p;
    std::unique_ptr<CellGrid<D>> grid;
    ParticleView<D> view;
    Lattice(int m, double l0, double re, double jitter, unsigned seed = 1) {
        std::mt19937 gen(seed);
        std::uniform_real_distribution<double> u(-jitter * l0, jitter * l0);
        const int mz = D == 3 ? m : 1;
        for (int c = 0; c < mz; ++c)
            for (int b = 0; b < m; ++b)
                for (int a = 0; a < m; ++a) {
                    Vec<D> p;
                    const int idx[3] = {a, b, c};
                    for (int k = 0; k < D; ++k) p[k] = idx[k] * l0 + u(gen);
                    x.push_back(p);
                }
        const std::size_t n = x.size();
        kind.assign(n, fluidKind), phase.assign(n, 0), rho.assign(n, 1.0), mu.assign(n, 1.0), p.assign(n, 0.0);
        Vec<D> lo, hi;
        for (int k = 0; k < D; ++k) lo[k] = -2 * l0, hi[k] = (m + 2) * l0;
        grid = std::make_unique<CellGrid<D>>(lo, hi, re);
        refresh();
    }
    // Rebuilds the grid and the view after positions or fields change.
    void refresh() {
        grid->build(x);
        view.n = int(x.size()), view.position = x.data(), view.pressure = p.data(), view.kind = kind.data();
        view.phase = phase.data(), view.rho = rho.data(), view.mu = mu.data(), view.grid = grid->view();
    }
    int centre() const {  // the particle nearest the middle
        int best = 0;
        double bd = 1e300;
        Vec<D> mid = x[0];
        for (int k = 0; k < D; ++k) mid[k] = 0.5 * (x.front()[k] + x.back()[k]);
        for (std::size_t i = 0; i < x.size(); ++i)
            if (norm2(x[i] - mid) < bd) bd = norm2(x[i] - mid), best = int(i);
        return best;
    }
};

} // namespace mmps::test
