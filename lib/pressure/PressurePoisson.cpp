#include "pressure/PressurePoisson.hpp"

#include "models/PressureGradient.hpp"

#include <algorithm>

namespace mmps {

template <int D>
PressurePoisson<D>::PressurePoisson(const SolutionSettings& settings)
    : solver_(settings) {}

template <int D>
PressurePoisson<D>::~PressurePoisson() = default;

template <int D>
void PressurePoisson<D>::assemble(const ParticleView<D>& p, const MpsConstants& c, const std::vector<char>& inSystem,
                                  const std::vector<double>& source, const double* diagonal) {
    const int n = p.n;
    unknown_.assign(n, -1);
    particleOfRow_.clear();
    for (int i = 0; i < n; ++i)
        if (inSystem[i]) unknown_[i] = int(particleOfRow_.size()), particleOfRow_.push_back(i);
    const int rows = int(particleOfRow_.size());

    // Pass 1: entries per row (diagonal + neighbours in the system).
    std::vector<int> start(rows + 1, 0);
#pragma omp parallel for schedule(static)
    for (int r = 0; r < rows; ++r) {
        const int i = particleOfRow_[r];
        int count = 1;
        p.grid.forEachNear(p.position, p.position[i], c.reL, [&](int j, const Vec<D>&, double) {
            if (j != i && unknown_[j] >= 0) ++count;
        });
        start[r + 1] = count;
    }
    for (int r = 0; r < rows; ++r) start[r + 1] += start[r];

    // Pass 2: fill. The matrix is symmetric, so the row-wise arrays are also its compressed columns.
    A_.resize(rows, rows);
    A_.resizeNonZeros(start[rows]);
    std::copy(start.begin(), start.end(), A_.outerIndexPtr());
    int* inner = A_.innerIndexPtr();
    double* value = A_.valuePtr();
    b_.resize(rows);
#pragma omp parallel for schedule(static)
    for (int r = 0; r < rows; ++r) {
        const int i = particleOfRow_[r];
        thread_local std::vector<std::pair<int, double>> entries;  // reused: no allocation per row
        entries.clear();
        double diag = diagonal ? diagonal[i] : 0.0;
        p.grid.forEachNear(p.position, p.position[i], c.reL, [&](int j, const Vec<D>&, double dist) {
            if (j == i || !carriesPressure(p.kind[j])) return;
            const double a = ppeCoefficient<D>(dist, p.rho[i], p.rho[j], c);
            diag += a;
            if (unknown_[j] >= 0) entries.emplace_back(unknown_[j], -a);
        });
        entries.emplace_back(r, diag);
        std::sort(entries.begin(), entries.end());
        int k = start[r];
        for (const auto& [col, v] : entries) inner[k] = col, value[k] = v, ++k;
        b_[r] = source[i];
    }
}

template <int D>
PpeResult PressurePoisson<D>::solve(std::vector<double>& pressure) {
    const int rows = int(particleOfRow_.size());
    PpeResult res;
    res.unknowns = rows;
    Eigen::VectorXd x(rows);
    for (int r = 0; r < rows; ++r) x[r] = pressure[particleOfRow_[r]];
    std::fill(pressure.begin(), pressure.end(), 0.0);
    if (rows == 0) return res;
    const SolveResult solved = solver_.solve(A_, b_, x);
    res.iterations = solved.iterations, res.residual = solved.residual, res.converged = solved.converged;
    for (int r = 0; r < rows; ++r) pressure[particleOfRow_[r]] = x[r];
    return res;
}

template class PressurePoisson<2>;
template class PressurePoisson<3>;

} // namespace mmps
