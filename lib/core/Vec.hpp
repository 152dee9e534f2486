// Small fixed-size vector used by every per-particle kernel.
// Plain struct (no Eigen) so that the same code compiles for host and device.
#pragma once
#include <cmath>

#if defined(__CUDACC__)
#define MMPS_HD __host__ __device__ inline
#define MMPS_HD_LAMBDA __host__ __device__  // [=] MMPS_HD_LAMBDA (int i) { ... }: one body for both launchers
#else
#define MMPS_HD inline
#define MMPS_HD_LAMBDA
#endif

namespace mmps {

template <int D>
struct Vec {
    double v[D];

    MMPS_HD static Vec zero() { Vec r; for (int k = 0; k < D; ++k) r.v[k] = 0.0; return r; }
    MMPS_HD double& operator[](int k) { return v[k]; }
    MMPS_HD const double& operator[](int k) const { return v[k]; }
    MMPS_HD Vec& operator+=(const Vec& o) { for (int k = 0; k < D; ++k) v[k] += o.v[k]; return *this; }
    MMPS_HD Vec& operator-=(const Vec& o) { for (int k = 0; k < D; ++k) v[k] -= o.v[k]; return *this; }
    MMPS_HD Vec& operator*=(double s) { for (int k = 0; k < D; ++k) v[k] *= s; return *this; }
};

template <int D> MMPS_HD Vec<D> operator+(Vec<D> a, const Vec<D>& b) { return a += b; }
template <int D> MMPS_HD Vec<D> operator-(Vec<D> a, const Vec<D>& b) { return a -= b; }
template <int D> MMPS_HD Vec<D> operator*(Vec<D> a, double s) { return a *= s; }
template <int D> MMPS_HD Vec<D> operator*(double s, Vec<D> a) { return a *= s; }
template <int D> MMPS_HD Vec<D> operator-(Vec<D> a) { return a *= -1.0; }

template <int D> MMPS_HD double dot(const Vec<D>& a, const Vec<D>& b) {
    double s = 0.0;
    for (int k = 0; k < D; ++k) s += a.v[k] * b.v[k];
    return s;
}
template <int D> MMPS_HD double norm2(const Vec<D>& a) { return dot(a, a); }
template <int D> MMPS_HD double norm(const Vec<D>& a) { return sqrt(dot(a, a)); }

} // namespace mmps
