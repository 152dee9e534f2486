#include "pressure/SymmetricSolver.hpp"

#include "pressure/ZeroFillIncompleteCholesky.hpp"

#include "core/Error.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <stdexcept>
#include <type_traits>

namespace mmps {

struct SymmetricSolver::Methods {
    using Matrix = Eigen::SparseMatrix<double>;
    // ordering natural (the default): the incomplete factorisation keeps the particles' own order. The solver
    // stores them in cell order (re-sorted every 20 steps), a banded ordering on which CG needs fewer iterations
    // than with Eigen's default AMD ordering, whose computation every step also costs time
    // (bench/pressurePreconditioner.sh).
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>> cgIcNatural;
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>> cgIcAmd;
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, ZeroFillIncompleteCholesky> cgIc0;
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cgDiagonal;
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Eigen::IdentityPreconditioner> cgNone;
    using Cholmod = Eigen::CholmodSupernodalLLT<Matrix, Eigen::Lower>;
    Cholmod cholmod;
};

SymmetricSolver::SymmetricSolver(const SolutionSettings& settings)
    : settings_(settings), methods_(std::make_unique<Methods>()) {}

SymmetricSolver::~SymmetricSolver() = default;

// One switch over the configured method, for compute and solve alike.
template <class F>
void SymmetricSolver::withMethod(F&& f) {
    if (settings_.solver == "CHOLMOD") f(methods_->cholmod);
    else if (settings_.preconditioner == "incompleteCholesky") {
        if (settings_.ordering == "AMD") f(methods_->cgIcAmd);
        else f(methods_->cgIcNatural);
    } else if (settings_.preconditioner == "IC0") f(methods_->cgIc0);
    else if (settings_.preconditioner == "diagonal") f(methods_->cgDiagonal);
    else f(methods_->cgNone);
}

void SymmetricSolver::compute(const Eigen::SparseMatrix<double>& A) {
    A_ = &A;
    withMethod([&](auto& method) {
        method.compute(A);
        factorised_ = method.info() == Eigen::Success;
    });
}

SolveResult SymmetricSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    if (!A_) throw std::logic_error("SymmetricSolver::solve(b, x) before compute(A)");
    SolveResult res;
    const double bnorm = b.norm();
    if (bnorm == 0) {
        x.setZero();
        return res;
    }
    withMethod([&](auto& method) {
        if constexpr (std::is_same_v<std::decay_t<decltype(method)>, Methods::Cholmod>) {
            // A failed Cholesky factorisation is no convergence matter (more iterations would not help): the
            // matrix is not positive definite, which the state of the step has made it.
            if (!factorised_)
                throw SolverError("CHOLMOD could not factorise the matrix of a symmetric solve (PPE or implicit viscosity): "
                                  "it is not positive definite in this state (system/mpsSolution solver: CHOLMOD); "
                                  "solver: CG, which reports its residual, tells more, and a smaller deltaT in "
                                  "system/controlDict may avoid the state");
            x = method.solve(b), res.iterations = 1;
        } else {
            method.setTolerance(settings_.tolerance);
            method.setMaxIterations(settings_.maxIter);
            x = method.solveWithGuess(b, x);
            res.iterations = int(method.iterations());
            res.converged = method.info() == Eigen::Success;
        }
    });
    res.residual = (b - *A_ * x).norm() / bnorm;
    if (!(res.residual <= settings_.tolerance * 10)) res.converged = false;
    return res;
}

SolveResult SymmetricSolver::solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
    compute(A);
    return solve(b, x);
}

} // namespace mmps
