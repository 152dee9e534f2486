#include "neighbours/CellGrid.hpp"

#include <cmath>

namespace mmps {

template <int D>
CellGrid<D>::CellGrid(const Vec<D>& lower, const Vec<D>& upper, double cellSize) : upper_(upper) {
    view_.origin = lower;
    view_.cellSize = cellSize;
    std::size_t cells = 1;
    for (int k = 0; k < D; ++k) {
        view_.dims[k] = std::max(1, int(std::ceil((upper[k] - lower[k]) / cellSize)));
        cells *= std::size_t(view_.dims[k]);
    }
    cellStart_.assign(cells + 1, 0);
}

template <int D>
bool CellGrid<D>::contains(const Vec<D>& x) const {
    for (int k = 0; k < D; ++k)
        if (!(x[k] >= view_.origin[k] && x[k] <= upper_[k])) return false;  // also false for NaN
    return true;
}

template <int D>
int CellGrid<D>::build(const std::vector<Vec<D>>& position) {
    const int n = int(position.size());
    cellOf_.resize(n);
    sorted_.resize(n);
    std::fill(cellStart_.begin(), cellStart_.end(), 0);
    int outside = -1;
    for (int i = 0; i < n; ++i) {
        if (!contains(position[i]) && outside < 0) outside = i;
        int c[D];
        for (int k = 0; k < D; ++k) c[k] = view_.cellCoord(position[i][k], k);
        cellOf_[i] = view_.linear(c);
        ++cellStart_[cellOf_[i] + 1];
    }
    for (std::size_t c = 1; c < cellStart_.size(); ++c) cellStart_[c] += cellStart_[c - 1];
    std::vector<int> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (int i = 0; i < n; ++i) sorted_[fill[cellOf_[i]]++] = i;  // stable: keeps index order inside a cell
    view_.cellStart = cellStart_.data();
    view_.sorted = sorted_.data();
    return outside;
}

template class CellGrid<2>;
template class CellGrid<3>;

} // namespace mmps
