#include "preprocessing/ParticleGenerator.hpp"

#include "core/Log.hpp"

#include <cmath>
#include <cstdio>
#include <random>

namespace mmps {

LatticeBox latticeBox(const GenerateSettings& g, const SchemeSettings& s) {
    LatticeBox b;
    b.dimension = g.dimension;
    b.spacing = g.spacing;
    for (int k = 0; k < g.dimension; ++k) {
        const double L = g.domainMax[k] - g.domainMin[k];
        b.cells[k] = std::max(1, int(std::lround(L / g.spacing)));
        b.lower[k] = g.domainMin[k];
        b.upper[k] = g.domainMin[k] + b.cells[k] * g.spacing;
    }
    const int dummies = std::max(1, int(std::ceil(s.reGradient - 1e-9)) - 1);
    b.wallLayers = 1 + dummies;
    return b;
}

namespace {

template <int D>
bool inside(const Region& r, const Vec<D>& x) {
    if (r.type == "box") {
        for (int k = 0; k < D; ++k)
            if (x[k] < r.min[k] || x[k] > r.max[k]) return false;
        return true;
    }
    if (r.type == "circle" || r.type == "sphere") {
        double d2 = 0;
        for (int k = 0; k < D; ++k) d2 += (x[k] - r.centre[k]) * (x[k] - r.centre[k]);
        return d2 <= r.radius * r.radius;
    }
    // cylinder (3D only): projection on the axis within [0, 1], distance to the axis within the radius
    if constexpr (D == 3) {
        double len2 = 0, t = 0;
        for (int k = 0; k < 3; ++k) len2 += r.axis[k] * r.axis[k], t += (x[k] - r.base[k]) * r.axis[k];
        t /= len2;
        if (t < 0 || t > 1) return false;
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
            const double e = x[k] - r.base[k] - t * r.axis[k];
            d2 += e * e;
        }
        return d2 <= r.radius * r.radius;
    }
    return false;
}

// Taylor-Green vortices in cells of side L from the box's min corner: in 2D u = U sin(kx) cos(ky),
// v = -U cos(kx) sin(ky), k = pi / L, divergence-free and an exact decaying Navier-Stokes solution
// (U exp(-2 nu k^2 t)) that also meets free-slip walls on the cell edges; in 3D the classical initial field
// u = U sin(kx) cos(ky) cos(kz), v = -U cos(kx) sin(ky) cos(kz), w = 0 (divergence-free, not a steady mode).
template <int D>
void addTaylorGreen(const Region& r, const Vec<D>& x, Vec<D>& u) {
    const double k = M_PI / r.taylorGreenCell, U = r.taylorGreenAmplitude;
    const double X = k * (x[0] - r.min[0]), Y = k * (x[1] - r.min[1]);
    const double Z = D == 3 ? std::cos(k * (x[D - 1] - r.min[D - 1])) : 1.0;
    u[0] += U * std::sin(X) * std::cos(Y) * Z;
    u[1] -= U * std::cos(X) * std::sin(Y) * Z;
}

} // namespace

template <int D>
ParticleSet<D> generateParticles(const GenerateSettings& g, const LatticeBox& box) {
    ParticleSet<D> ps;
    const double l0 = box.spacing;
    const int m = box.wallLayers;
    std::mt19937 jitterEngine{static_cast<std::uint32_t>(g.jitterSeed)};
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int k = 0; k < D; ++k) lo[k] = -m, hi[k] = box.cells[k] + m;
    for (int c = lo[2]; c < hi[2]; ++c)
        for (int b = lo[1]; b < hi[1]; ++b)
            for (int a = lo[0]; a < hi[0]; ++a) {
                const int idx[3] = {a, b, c};
                Vec<D> x;
                int layer = -1;  // wall layer (0 wall, >0 dummy), -1 inside the box
                for (int k = 0; k < D; ++k) {
                    x[k] = box.lower[k] + (idx[k] + 0.5) * l0;
                    const int depth = idx[k] < 0 ? -idx[k] - 1 : (idx[k] >= box.cells[k] ? idx[k] - box.cells[k] : -1);
                    layer = std::max(layer, depth);
                }
                if (layer >= 0) {
                    ps.add(x, Vec<D>::zero(), -1, layer == 0 ? wallKind : dummyKind);
                    continue;
                }
                const Region* owner = nullptr;
                for (const Region& r : g.regions)
                    if (inside<D>(r, x)) owner = &r;  // later regions override earlier ones
                if (!owner || owner->empty) continue;
                Vec<D> u;
                for (int k = 0; k < D; ++k) u[k] = owner->velocity[k];
                if (owner->taylorGreenAmplitude != 0) addTaylorGreen<D>(*owner, x, u);
                if (g.jitter > 0)  // after the region test, so that jitter does not change which particles exist
                    for (int k = 0; k < D; ++k) x[k] += g.jitter * l0 * unit(jitterEngine);
                ps.add(x, u, owner->phase, fluidKind);
            }
    return ps;
}

template ParticleSet<2> generateParticles<2>(const GenerateSettings&, const LatticeBox&);
template ParticleSet<3> generateParticles<3>(const GenerateSettings&, const LatticeBox&);

} // namespace mmps
