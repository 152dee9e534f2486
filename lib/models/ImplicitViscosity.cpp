#include "models/ImplicitViscosity.hpp"

#include "models/Viscosity.hpp"

#include <algorithm>
#include <utility>

namespace mmps {

template <int D>
SolveResult ImplicitViscosity<D>::predict(const ParticleView<D>& p, const MpsConstants& c, const BoxWalls<D>& walls,
                                          double dt, const std::vector<Vec<D>>& acceleration, std::vector<Vec<D>>& uStar) {
    const int n = p.n;
    row_.assign(n, -1);
    particle_.clear();
    for (int i = 0; i < n; ++i)
        if (p.kind[i] == fluidKind) row_[i] = int(particle_.size()), particle_.push_back(i);
    const int rows = int(particle_.size());
    SolveResult worst;  // the largest residual of the D solves, their iterations summed
    std::vector<std::pair<int, double>> offDiagonal;
    for (int k = 0; k < D; ++k) {
        // Rows of component k: the image signs differ between components (free-slip walls), so each has its matrix.
        std::vector<Eigen::Triplet<double>> entries;
        entries.reserve(std::size_t(rows) * 24);
        b_.resize(rows), x_.resize(rows);
        for (int r = 0; r < rows; ++r) {
            const int i = particle_[r];
            double diag = p.rho[i] / dt;
            offDiagonal.clear();
            forEachViscousPair(i, p, c, walls, [&](int j, const double* sign, double a) {
                diag += a;
                if (j == i) diag -= sign[k] * a;  // i's own image
                else offDiagonal.emplace_back(row_[j], -sign[k] * a);
            });
            entries.emplace_back(r, r, diag);
            for (const auto& [col, v] : offDiagonal) entries.emplace_back(r, col, v);
            b_[r] = p.rho[i] * (p.velocity[i][k] / dt + acceleration[i][k]);
            x_[r] = p.velocity[i][k];
        }
        A_.resize(rows, rows);
        A_.setFromTriplets(entries.begin(), entries.end());  // sums the duplicates of several images of one j
        const SolveResult res = solver_.solve(A_, b_, x_);
        const int iterations = worst.iterations + res.iterations;
        if ((worst.converged && !res.converged) || (worst.converged == res.converged && res.residual > worst.residual)) worst = res;
        worst.iterations = iterations;
        for (int r = 0; r < rows; ++r) uStar[particle_[r]][k] = x_[r];
    }
    return worst;
}

template class ImplicitViscosity<2>;
template class ImplicitViscosity<3>;

} // namespace mmps
