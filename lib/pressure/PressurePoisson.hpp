// The pressure Poisson equation: assembly of Eqs. (10)/(13) as a symmetric positive definite system
// A p = b, and its solution with Eigen's preconditioned CG or SuiteSparse CHOLMOD.
#pragma once
#include "caseIO/CaseSettings.hpp"
#include "operators/ParticleView.hpp"
#include "pressure/SymmetricSolver.hpp"

#include <Eigen/Sparse>
#include <memory>
#include <utility>
#include <vector>

namespace mmps {

struct PpeResult {
    int unknowns = 0;
    int iterations = 0;
    double residual = 0;  // |b - A p| / |b|
    bool converged = true;
};

template <int D>
class PressurePoisson {
public:
    explicit PressurePoisson(const SolutionSettings& settings);
    ~PressurePoisson();

    // Rows for the particles with inSystem[i] (fluid and wall particles off the free surface).
    // Row i: sum_j a_ij (p_i - p_j) + diagonal[i] p_i = source[i], a_ij from Eq. (13); neighbours that
    // carry pressure but are not in the system (free surface: p = 0) only add to the diagonal.
    // `diagonal` may be null (no compressible term).
    void assemble(const ParticleView<D>& p, const MpsConstants& c, const std::vector<char>& inSystem,
                  const std::vector<double>& source, const double* diagonal);
    // Solves, starting from `pressure` (the previous step's field), writes the result back into it:
    // particles not in the system get p = 0.
    PpeResult solve(std::vector<double>& pressure);

    const Eigen::SparseMatrix<double>& matrix() const { return A_; }
    const Eigen::VectorXd& rhs() const { return b_; }

private:
    SymmetricSolver solver_;
    std::vector<int> unknown_;  // particle -> row, -1 if not in the system
    std::vector<int> particleOfRow_;
    Eigen::SparseMatrix<double> A_;
    std::vector<std::vector<std::pair<int, double>>> threadEntries_;  // assembly buffers, one per thread
    Eigen::VectorXd b_;
};

extern template class PressurePoisson<2>;
extern template class PressurePoisson<3>;

} // namespace mmps
