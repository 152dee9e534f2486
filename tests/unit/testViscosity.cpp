// The viscous term of Eq. (4): explicit acceleration and the implicit (backward Euler) prediction.
#include "Lattice.hpp"
#include "models/ImplicitViscosity.hpp"
#include "models/Viscosity.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace mmps;
using test::Lattice;

namespace {
template <int D>
BoxWalls<D> farWalls() {  // no mirror images: the planes are beyond every kernel radius
    BoxWalls<D> w;
    for (int k = 0; k < D; ++k) w.lower[k] = -1e3, w.upper[k] = 1e3, w.tangentialSign[k][0] = w.tangentialSign[k][1] = -1;
    return w;
}
MpsConstants constants(int D, double l0) {
    const LatticeConstants kl = latticeConstants(D, l0, 3.1 * l0);
    MpsConstants c;
    c.l0 = l0, c.reG = c.reL = kl.re, c.n0G = c.n0L = kl.n0, c.lambdaL = kl.lambda;
    return c;
}
} // namespace

TEST_CASE("implicit viscosity tends to the explicit Eq. (4) as dt -> 0, and obeys a maximum principle", "[unit][viscosity]") {
    constexpr int D = 2;
    const double l0 = 0.05;
    Lattice<D> lat(20, l0, 3.1 * l0, 0.1);
    const MpsConstants c = constants(D, l0);
    std::vector<Vec<D>> u(lat.x.size()), a(lat.x.size(), Vec<D>::zero()), uStar(lat.x.size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = Vec<D>{std::sin(3 * lat.x[i][0]), std::cos(2 * lat.x[i][1])};
    for (std::size_t i = 0; i < u.size(); ++i) lat.mu[i] = i % 2 ? 1.0 : 0.1;  // harmonic means of unequal pairs
    lat.view.velocity = u.data();
    SolutionSettings tight;
    tight.tolerance = 1e-12;
    ImplicitViscosity<D> implicit(tight);
    const BoxWalls<D> walls = farWalls<D>();

    const double dt = 1e-7;
    const SolveResult r = implicit.predict(lat.view, c, walls, dt, a, uStar);
    CHECK(r.converged);
    double worst = 0, scale = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
        const Vec<D> explicitRate = viscousAcceleration(int(i), lat.view, c, walls);
        const Vec<D> implicitRate = (uStar[i] - u[i]) * (1.0 / dt);
        worst = std::max(worst, std::sqrt(norm2(explicitRate - implicitRate)));
        scale = std::max(scale, std::sqrt(norm2(explicitRate)));
    }
    CHECK(worst < 1e-4 * scale);  // O(dt) apart

    // A large step: backward Euler damps without overshoot, every component stays within its initial range.
    implicit.predict(lat.view, c, walls, 10.0, a, uStar);
    for (int k = 0; k < D; ++k) {
        double lo = 1e300, hi = -1e300;
        for (const auto& v : u) lo = std::min(lo, v[k]), hi = std::max(hi, v[k]);
        for (const auto& v : uStar) {
            CHECK(v[k] >= lo - 1e-9);
            CHECK(v[k] <= hi + 1e-9);
        }
    }
}

TEST_CASE("implicit viscosity: uniform flow stays uniform off the walls, free-slip images damp only the normal component", "[unit][viscosity]") {
    constexpr int D = 2;
    const double l0 = 0.05;
    Lattice<D> lat(16, l0, 3.1 * l0, 0.0);
    const MpsConstants c = constants(D, l0);
    // Free-slip walls half a spacing outside the lattice, all around: mirror images keep tangential velocity.
    BoxWalls<D> walls;
    for (int k = 0; k < D; ++k)
        walls.lower[k] = -0.5 * l0, walls.upper[k] = 15.5 * l0, walls.tangentialSign[k][0] = walls.tangentialSign[k][1] = 1;
    std::vector<Vec<D>> u(lat.x.size(), Vec<D>{0.3, 0.0}), a(lat.x.size(), Vec<D>{0.0, -9.81}), uStar(lat.x.size());
    lat.view.velocity = u.data();
    SolutionSettings tight;
    tight.tolerance = 1e-12;
    ImplicitViscosity<D> implicit(tight);
    const double dt = 1e-3;
    implicit.predict(lat.view, c, walls, dt, a, uStar);
    // At a wall the normal component meets its reversed image (Eq. 22) and is damped; far from the walls the flow
    // keeps u* = u + a dt up to the implicit step's reach (nu dt = 1e-3 m^2 against 7 l0 to the walls: 5e-5).
    const int centre = lat.centre();
    CHECK(uStar[centre][0] == Approx(0.3).epsilon(1e-4));
    CHECK(uStar[centre][1] == Approx(-9.81 * dt).epsilon(1e-4));
    for (std::size_t i = 0; i < uStar.size(); ++i)
        if (lat.x[i][1] < 0.5 * l0) CHECK(std::abs(uStar[i][1]) < 0.99 * 9.81 * dt);  // normal, first row: damped by 2-5 %
}
