// A symmetric positive definite sparse solve, A x = b, with the method of a SolutionSettings block: Eigen's
// conjugate gradients (incomplete-Cholesky, diagonal or no preconditioner) or SuiteSparse CHOLMOD. Shared by the
// pressure Poisson equation and the implicit viscous step.
#pragma once
#include "caseIO/CaseSettings.hpp"

#include <Eigen/Sparse>
#include <memory>

namespace mmps {

struct SolveResult {
    int iterations = 0;
    double residual = 0;  // |b - A x| / |b|
    bool converged = true;
};

class SymmetricSolver {
public:
    explicit SymmetricSolver(const SolutionSettings& settings);
    ~SymmetricSolver();
    // Solves from the guess in x and leaves the solution there. b = 0 gives x = 0.
    SolveResult solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b, Eigen::VectorXd& x);
    const SolutionSettings& settings() const { return settings_; }

private:
    struct Methods;
    SolutionSettings settings_;
    std::unique_ptr<Methods> methods_;
};

} // namespace mmps
