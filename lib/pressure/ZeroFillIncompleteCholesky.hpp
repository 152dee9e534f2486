// Incomplete Cholesky without fill, IC(0): A ~ L L^T with L on the lower triangle's own pattern,
//   l_ij = (a_ij - sum_{k<j} l_ik l_jk) / l_jj  (j < i, a_ij != 0),   l_ii = sqrt(a_ii - sum_{k<i} l_ik^2).
// For the PPE matrix (positive diagonal, non-positive off-diagonals, diagonally dominant: an M-matrix) it exists
// and is positive definite (Meijerink & van der Vorst 1977); a pivot that is not positive (round-off on a
// singular closed box) is replaced by a_ii, which keeps M = L L^T positive definite. Its set-up is one pass of
// sparse row products on the matrix's own pattern, with no ordering, fill or threshold search.
// The Eigen preconditioner interface, for Eigen::ConjugateGradient with Lower | Upper (both triangles stored).
#pragma once
#include <Eigen/Sparse>

#include <cmath>
#include <vector>

namespace mmps {

class ZeroFillIncompleteCholesky {
public:
    using Scalar = double;
    using StorageIndex = int;
    enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };

    ZeroFillIncompleteCholesky() = default;
    template <typename MatrixType>
    explicit ZeroFillIncompleteCholesky(const MatrixType& A) { compute(A); }

    Eigen::Index rows() const { return Eigen::Index(start_.empty() ? 0 : start_.size() - 1); }
    Eigen::Index cols() const { return rows(); }

    template <typename MatrixType>
    ZeroFillIncompleteCholesky& analyzePattern(const MatrixType&) { return *this; }

    // Row i of L from column i of the symmetric column-major matrix: its entries above the diagonal are a_ij, j < i.
    // The sum over k < j of l_ik l_jk runs over row j of L against row i held in a dense work vector (zero where
    // row i has no entry), with no search and no branch: row j's columns are all below j, where row i's entries
    // are final. The products with zeros leave the sum unchanged, so it equals the sparse merge exactly.
    template <typename MatrixType>
    ZeroFillIncompleteCholesky& factorize(const MatrixType& A) {
        const int n = int(A.rows());
        start_.assign(std::size_t(n) + 1, 0);
        column_.clear(), value_.clear();
        work_.assign(std::size_t(n), 0.0);
        for (int i = 0; i < n; ++i) {
            double aii = 0;
            for (typename MatrixType::InnerIterator it(A, i); it; ++it) {
                const int j = int(it.index());
                if (j < i) column_.push_back(j), value_.push_back(it.value());
                else if (j == i) aii = it.value();
            }
            // l_ij for the row's entries in increasing j; the row's earlier entries are final when l_ij is formed
            const int rowStart = start_[std::size_t(i)];
            const int rowEnd = int(column_.size());
            double sum2 = 0;
            for (int k = rowStart; k < rowEnd; ++k) {
                const int j = column_[std::size_t(k)];
                double s = value_[std::size_t(k)];
                const int bEnd = diagonal_(j);
                for (int b = start_[std::size_t(j)]; b < bEnd; ++b)
                    s -= work_[std::size_t(column_[std::size_t(b)])] * value_[std::size_t(b)];
                const double lij = s / value_[std::size_t(bEnd)];
                value_[std::size_t(k)] = lij, work_[std::size_t(j)] = lij;
                sum2 += lij * lij;
            }
            for (int k = rowStart; k < rowEnd; ++k) work_[std::size_t(column_[std::size_t(k)])] = 0.0;
            double pivot = aii - sum2;
            if (!(pivot > 0)) pivot = aii > 0 ? aii : 1.0;  // not an M-matrix row here: keep M positive definite
            column_.push_back(i), value_.push_back(std::sqrt(pivot));
            start_[std::size_t(i) + 1] = int(column_.size());
        }
        return *this;
    }

    template <typename MatrixType>
    ZeroFillIncompleteCholesky& compute(const MatrixType& A) { return factorize(A); }

    // x = (L L^T)^-1 b: L y = b by rows, then L^T x = y by columns of L^T (the rows of L), backwards.
    template <typename Rhs>
    Eigen::VectorXd solve(const Rhs& b) const {
        const int n = int(rows());
        Eigen::VectorXd x(n);
        for (int i = 0; i < n; ++i) {
            double s = b[i];
            const int d = diagonal_(i);
            for (int k = start_[std::size_t(i)]; k < d; ++k) s -= value_[std::size_t(k)] * x[column_[std::size_t(k)]];
            x[i] = s / value_[std::size_t(d)];
        }
        for (int i = n - 1; i >= 0; --i) {
            const int d = diagonal_(i);
            x[i] /= value_[std::size_t(d)];
            const double xi = x[i];
            for (int k = start_[std::size_t(i)]; k < d; ++k) x[column_[std::size_t(k)]] -= value_[std::size_t(k)] * xi;
        }
        return x;
    }

    Eigen::ComputationInfo info() const { return Eigen::Success; }

    // L as a sparse matrix (for checks: L L^T equals A on A's pattern).
    Eigen::SparseMatrix<double, Eigen::RowMajor> lowerFactor() const {
        const int n = int(rows());
        Eigen::SparseMatrix<double, Eigen::RowMajor> L(n, n);
        std::vector<Eigen::Triplet<double>> t;
        for (int i = 0; i < n; ++i)
            for (int k = start_[std::size_t(i)]; k < start_[std::size_t(i) + 1]; ++k)
                t.emplace_back(i, column_[std::size_t(k)], value_[std::size_t(k)]);
        L.setFromTriplets(t.begin(), t.end());
        return L;
    }

private:
    int diagonal_(int i) const { return start_[std::size_t(i) + 1] - 1; }  // l_ii closes row i
    std::vector<int> start_;     // row i of L: [start_[i], start_[i+1]), columns ascending, the diagonal last
    std::vector<int> column_;
    std::vector<double> value_;
    std::vector<double> work_;  // row i of L, dense, during factorize
};

} // namespace mmps
