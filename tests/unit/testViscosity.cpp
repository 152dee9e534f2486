// The viscous term of Eq. (4): explicit acceleration and the implicit (backward Euler) prediction.
#include "Lattice.hpp"
#include "models/ImplicitViscosity.hpp"
#include "models/Viscosity.hpp"
#include "models/ViscousStress.hpp"

#include <array>
#include <map>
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
// The largest |a_ij - a_ji| of the pairs of forEachViscousPair (images summed with their signs, per component) over
// the largest |a_ij|: 0 where every pair is mutual, as the implicit system's symmetry needs.
template <int D>
double pairAsymmetry(const Lattice<D>& lat, const MpsConstants& c, const BoxWalls<D>& walls) {
    std::map<std::pair<int, int>, std::array<double, D>> m;  // sum over i's images of j of a sign, per component
    for (int i = 0; i < int(lat.x.size()); ++i) {
        if (lat.kind[i] != fluidKind) continue;
        forEachViscousPair(i, lat.view, c, walls, ViscosityMean::harmonic, [&](int j, const double* sign, double a) {
            for (int k = 0; k < D; ++k) m[{i, j}][k] += a * sign[k];
        });
    }
    double worst = 0, largest = 0;
    for (const auto& [ij, v] : m)
        for (int k = 0; k < D; ++k) {
            const auto back = m.find({ij.second, ij.first});
            const double other = back == m.end() ? 0.0 : back->second[k];
            worst = std::max(worst, std::abs(v[k] - other)), largest = std::max(largest, std::abs(v[k]));
        }
    return largest > 0 ? worst / largest : 0.0;
}
} // namespace

TEST_CASE("the pair viscosity of Eq. (4): harmonic (the paper) and arithmetic means", "[unit][viscosity]") {
    // Liquid and gas of Hysing case 2 (ratio 100): the series value is about twice the gas's viscosity.
    CHECK(interparticleViscosity(10.0, 0.1, ViscosityMean::harmonic) == Approx(2.0 / 10.1));
    CHECK(interparticleViscosity(0.1, 10.0, ViscosityMean::harmonic) == Approx(2.0 / 10.1));
    CHECK(interparticleViscosity(10.0, 0.1, ViscosityMean::arithmetic) == Approx(5.05));
    CHECK(interparticleViscosity(0.0, 0.0, ViscosityMean::harmonic) == 0.0);
    for (ViscosityMean mean : {ViscosityMean::harmonic, ViscosityMean::arithmetic})
        CHECK(interparticleViscosity(0.7, 0.7, mean) == Approx(0.7));

    // One viscosity: the two means give the same Eq. (4), to round-off (the option changes nothing in one phase).
    constexpr int D = 2;
    const double l0 = 0.05;
    Lattice<D> lat(12, l0, 3.1 * l0, 0.1);
    const MpsConstants c = constants(D, l0);
    std::vector<Vec<D>> u(lat.x.size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = Vec<D>{std::sin(3 * lat.x[i][0]), lat.x[i][1] * lat.x[i][0]};
    for (double& m : lat.mu) m = 0.3;
    lat.view.velocity = u.data();
    const BoxWalls<D> walls = farWalls<D>();
    for (std::size_t i = 0; i < u.size(); ++i) {
        const Vec<D> h = viscousAcceleration(int(i), lat.view, c, walls, ViscosityMean::harmonic);
        const Vec<D> a = viscousAcceleration(int(i), lat.view, c, walls, ViscosityMean::arithmetic);
        CHECK(std::abs(h[0] - a[0]) <= 1e-12 * (1 + std::abs(h[0])));
        CHECK(std::abs(h[1] - a[1]) <= 1e-12 * (1 + std::abs(h[1])));
    }
    // Two viscosities: every pair's coefficient is 2D/(n0 lambda) mu_ij W with mu_ij the chosen mean.
    for (std::size_t i = 0; i < u.size(); ++i) lat.mu[i] = i % 2 ? 1.0 : 0.1;
    const double scale = 2.0 * D / (c.n0L * c.lambdaL);
    for (ViscosityMean mean : {ViscosityMean::harmonic, ViscosityMean::arithmetic}) {
        const int i = 6 * 12 + 6;  // an interior particle: its whole neighbourhood is in the lattice
        int pairs = 0;
        forEachViscousPair(i, lat.view, c, walls, mean, [&](int j, const double*, double a) {
            const double r = std::sqrt(norm2(lat.x[j] - lat.x[i]));
            CHECK(a == Approx(scale * interparticleViscosity(lat.mu[i], lat.mu[j], mean) * kernelWeight(r, c.reL)));
            ++pairs;
        });
        CHECK(pairs > 20);
    }
}

TEST_CASE("implicit viscosity tends to the explicit Eq. (4) as dt -> 0, and obeys a maximum principle", "[unit][viscosity]") {
    const ViscosityMean mean = GENERATE(ViscosityMean::harmonic, ViscosityMean::arithmetic);
    constexpr int D = 2;
    const double l0 = 0.05;
    Lattice<D> lat(20, l0, 3.1 * l0, 0.1);
    const MpsConstants c = constants(D, l0);
    std::vector<Vec<D>> u(lat.x.size()), a(lat.x.size(), Vec<D>::zero()), uStar(lat.x.size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = Vec<D>{std::sin(3 * lat.x[i][0]), std::cos(2 * lat.x[i][1])};
    for (std::size_t i = 0; i < u.size(); ++i) lat.mu[i] = i % 2 ? 1.0 : 0.1;  // unequal pairs: the means differ
    lat.view.velocity = u.data();
    SolutionSettings tight;
    tight.tolerance = 1e-12;
    ImplicitViscosity<D> implicit(tight);
    const BoxWalls<D> walls = farWalls<D>();

    const double dt = 1e-7;
    const SolveResult r = implicit.predict(lat.view, c, walls, mean, dt, a, uStar);
    CHECK(r.converged);
    double worst = 0, scale = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
        const Vec<D> explicitRate = viscousAcceleration(int(i), lat.view, c, walls, mean);
        const Vec<D> implicitRate = (uStar[i] - u[i]) * (1.0 / dt);
        worst = std::max(worst, std::sqrt(norm2(explicitRate - implicitRate)));
        scale = std::max(scale, std::sqrt(norm2(explicitRate)));
    }
    CHECK(worst < 1e-4 * scale);  // O(dt) apart

    // A large step: backward Euler damps without overshoot, every component stays within its initial range.
    implicit.predict(lat.view, c, walls, mean, 10.0, a, uStar);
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
    implicit.predict(lat.view, c, walls, ViscosityMean::harmonic, dt, a, uStar);
    // At a wall the normal component meets its reversed image (Eq. 22) and is damped; far from the walls the flow
    // keeps u* = u + a dt up to the implicit step's reach (nu dt = 1e-3 m^2 against 7 l0 to the walls: 5e-5).
    const int centre = lat.centre();
    CHECK(uStar[centre][0] == Approx(0.3).epsilon(1e-4));
    CHECK(uStar[centre][1] == Approx(-9.81 * dt).epsilon(1e-4));
    for (std::size_t i = 0; i < uStar.size(); ++i)
        if (lat.x[i][1] < 0.5 * l0) CHECK(std::abs(uStar[i][1]) < 0.99 * 9.81 * dt);  // normal, first row: damped by 2-5 %
}

TEST_CASE("mirror images in a box narrower than two Laplacian radii: the pairs stay mutual", "[unit][viscosity]") {
    // A slab 4 spacings wide (re = 3.1 l0): a particle is within re of both side walls and needs both images, or the
    // implicit viscous system is not symmetric and CG stalls (found in a 3D slab of risingBubble3D).
    constexpr int D = 2;
    const double l0 = 0.05;
    Lattice<D> lat(16, l0, 3.1 * l0, 0.05);
    for (std::size_t i = 0; i < lat.x.size(); ++i)
        if (lat.x[i][0] > 3.5 * l0 - 0.5 * l0) lat.kind[i] = dummyKind;  // four columns of fluid
    lat.refresh();
    const MpsConstants c = constants(D, l0);
    BoxWalls<D> walls;
    walls.lower[0] = -0.5 * l0, walls.upper[0] = 3.5 * l0, walls.lower[1] = -0.5 * l0, walls.upper[1] = 15.5 * l0;
    walls.tangentialSign[0][0] = walls.tangentialSign[0][1] = -1;  // no-slip sides
    walls.tangentialSign[1][0] = walls.tangentialSign[1][1] = 1;   // free-slip bottom and top
    int imagesOfBoth = 0;
    for (int i = 0; i < int(lat.x.size()); ++i)
        imagesOfBoth += lat.kind[i] == fluidKind && lat.x[i][0] - walls.lower[0] < c.reL && walls.upper[0] - lat.x[i][0] < c.reL;
    CHECK(imagesOfBoth > 0);
    CHECK(pairAsymmetry(lat, c, walls) <= 1e-12);
}

TEST_CASE("mirror images: a particle that has crossed a wall plane keeps the pairs mutual", "[unit][viscosity]") {
    // A fluid particle 1 l0 beyond the lower plane (collision pushes such a particle back a step later) found images
    // of particles up to re + 1 l0 from the wall, which do not look for images: the implicit system was not symmetric.
    constexpr int D = 2;
    const double l0 = 0.05;
    Lattice<D> lat(16, l0, 3.1 * l0, 0.05);
    BoxWalls<D> walls;
    for (int k = 0; k < D; ++k)
        walls.lower[k] = -0.5 * l0, walls.upper[k] = 15.5 * l0, walls.tangentialSign[k][0] = walls.tangentialSign[k][1] = -1;
    const int crossed = 8 * 16;  // column 0, row 8
    lat.x[crossed][0] = walls.lower[0] - 1.0 * l0;
    lat.refresh();
    CHECK(pairAsymmetry(lat, constants(D, l0), walls) <= 1e-12);
}

// viscosity.stress: full (models/ViscousStress.hpp). The velocity gradient with the corrective matrix is exact for
// a linear field on a perturbed lattice, and the transpose part div(mu grad u^T) is zero where mu is uniform; at a
// flat viscosity jump its integral across the interface is the jump of mu du_y/dx, as the continuum gives.
TEST_CASE("viscous stress transpose part: exact velocity gradient, zero at uniform viscosity, the stress jump at an interface", "[unit][viscosity]") {
    constexpr int D = 2;
    const double l0 = 0.05;
    const int m = 24;
    Lattice<D> lat(m, l0, 3.1 * l0, 0.1);
    const MpsConstants c = constants(D, l0);
    // Linear field u = A x: the gradient is A at every particle with a full neighbourhood, and close to it at the edges.
    const double A[2][2] = {{0.3, -1.2}, {0.7, -0.3}};
    std::vector<Vec<D>> u(lat.x.size());
    for (std::size_t i = 0; i < u.size(); ++i)
        for (int k = 0; k < D; ++k) u[i][k] = A[k][0] * lat.x[i][0] + A[k][1] * lat.x[i][1];
    lat.view.velocity = u.data();
    std::vector<VelocityGradient<D>> g(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) g[i] = velocityGradient(int(i), lat.view, c.reG, c.n0G);
    const int mid = lat.centre();
    for (int k = 0; k < D; ++k)
        for (int l = 0; l < D; ++l) CHECK(std::abs(g[mid].row[k][l] - A[k][l]) < 1e-10);

    // Uniform viscosity: no transpose force anywhere (the continuum's mu grad(div u) is left out by design).
    for (std::size_t i = 0; i < u.size(); ++i) {
        const Vec<D> a = viscousStressTransposeAcceleration(int(i), lat.view, g.data(), c.reG, c.n0G);
        CHECK(a[0] == 0.0);
        CHECK(a[1] == 0.0);
    }

    // Shear u = (0, s x) across y = y_m with mu1 below and mu2 above, rho = 1: the x-component of div(mu grad u^T)
    // is s (mu2 - mu1) delta(y - y_m), the y-component 0. Summed over a column of particles (each of height l0)
    // away from the lattice's edges, a_x l0 gives s (mu2 - mu1).
    const double s = 0.8, mu1 = 10.0, mu2 = 0.1;
    const double ym = 0.5 * (m - 1) * l0;
    for (std::size_t i = 0; i < u.size(); ++i) {
        u[i] = Vec<D>{0.0, s * lat.x[i][0]};
        lat.mu[i] = lat.x[i][1] < ym ? mu1 : mu2;
    }
    lat.refresh();
    lat.view.velocity = u.data();
    for (std::size_t i = 0; i < u.size(); ++i) g[i] = velocityGradient(int(i), lat.view, c.reG, c.n0G);
    // Columns by lattice index (particle i sits in column i % m), six in the middle, off the lattice's side edges.
    const int first = m / 2 - 3, columns = 6;
    double integral = 0, normal = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
        const int column = int(i) % m;
        if (column < first || column >= first + columns) continue;
        const Vec<D> a = viscousStressTransposeAcceleration(int(i), lat.view, g.data(), c.reG, c.n0G);
        integral += a[0] * l0, normal += a[1] * l0;
    }
    // On the exact lattice the discrete divergence of the step telescopes to the jump; the jitter (0.1 l0) moves it.
    const double expected = s * (mu2 - mu1) * columns;
    CHECK(std::abs(integral - expected) < 0.05 * std::abs(expected));  // 2.3 % at this jitter
    CHECK(std::abs(normal) < 0.05 * std::abs(expected));
}
