// The CPU backend's launcher: runs a per-particle function over all particles with OpenMP.
#pragma once
#include <algorithm>

namespace mmps::cpu {

template <class F>
void forEachParticle(int n, F&& f) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) f(i);
}

// max over particles of f(i)
template <class F>
double maxOver(int n, F&& f) {
    double m = 0;
#pragma omp parallel for schedule(static) reduction(max : m)
    for (int i = 0; i < n; ++i) m = std::max(m, f(i));
    return m;
}

} // namespace mmps::cpu
