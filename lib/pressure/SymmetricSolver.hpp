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
    // Factorises A (the preconditioner, or CHOLMOD's factor) for the solves that follow; A must outlive them.
    void compute(const Eigen::SparseMatrix<double>& A);
    // Solves A x = b with the last computed A, from the guess in x, and leaves the solution there. b = 0 gives x = 0.
    SolveResult solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
    // compute(A), then solve(b, x).
    SolveResult solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b, Eigen::VectorXd& x);
    const SolutionSettings& settings() const { return settings_; }

private:
    struct Methods;
    template <class F>
    void withMethod(F&& f);
    SolutionSettings settings_;
    std::unique_ptr<Methods> methods_;
    const Eigen::SparseMatrix<double>* A_ = nullptr;  // the last computed matrix
    bool factorised_ = false;                        // CHOLMOD's factorisation succeeded
};

} // namespace mmps
