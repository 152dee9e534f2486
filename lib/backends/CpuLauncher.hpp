// The CPU backend's launcher: runs a per-particle function over all particles with OpenMP.
#pragma once
#include <algorithm>
#include <cstdint>
#ifdef _OPENMP
#include <omp.h>
#endif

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

// The most threads the next parallel region can have (1 without OpenMP).
inline int maxThreads() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

// Inside a parallel region: the calling thread's index and its contiguous share [begin, end) of `count` items,
// the shares in thread order. For passes that keep per-thread buffers and stitch them together in that order.
struct ThreadShare {
    int thread = 0, begin = 0, end = 0;
};
inline ThreadShare threadShare(int count) {
    int t = 0, T = 1;
#ifdef _OPENMP
    t = omp_get_thread_num(), T = omp_get_num_threads();
#endif
    return {t, int(std::int64_t(count) * t / T), int(std::int64_t(count) * (t + 1) / T)};
}

} // namespace mmps::cpu
