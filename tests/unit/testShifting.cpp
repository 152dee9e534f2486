// Particle shifting (models/ParticleShifting.hpp): zero on a perfect lattice, moves a displaced particle back
// towards its lattice site, stops at a free surface, moves only along an interface between phases, respects its cap.
#include "Lattice.hpp"
#include "models/ParticleShifting.hpp"
#include "operators/Kernel.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

using namespace mmps;

namespace {
template <int D>
ShiftingParameters parameters(double l0, double re) {
    ShiftingParameters s;
    s.coefficient = 2, s.maxShift = 0.1, s.re = re, s.l0 = l0;
    forEachLatticeNeighbour(D, l0, re, [&](double r, double) { s.c0 += shiftingWeight(r, re); });
    return s;
}
} // namespace

TEMPLATE_TEST_CASE_SIG("particle shifting: zero on a lattice, back towards the site, none at a free surface, "
                       "along an interface, capped",
                       "[unit][shifting]", ((int D), D), 2, 3) {
    const double l0 = 0.1, re = 2.1 * l0, dt = 1e-3;
    test::Lattice<D> lat(D == 2 ? 11 : 7, l0, re, 0.0);
    std::vector<Vec<D>> u(lat.x.size(), Vec<D>::zero());
    for (auto& v : u) v[0] = 1.0;  // |u| = 1 m/s everywhere: D = A l0 |u| dt
    lat.view.velocity = u.data();
    const int c = lat.centre();
    const ShiftingParameters s = parameters<D>(l0, re);

    SECTION("a perfect lattice is left alone") {
        CHECK(norm(shiftDisplacement(c, lat.view, s, dt, nullptr)) < 1e-12 * l0);
    }
    SECTION("a particle pushed towards a neighbour moves back, by about A l0 |u| dt per unit gradient") {
        lat.x[c][1] += 0.2 * l0;
        lat.refresh();
        lat.view.velocity = u.data();
        const Vec<D> dr = shiftDisplacement(c, lat.view, s, dt, nullptr);
        CHECK(dr[1] < 0);                              // back down, away from the crowded side
        CHECK(std::abs(dr[0]) < 1e-9 * l0);            // symmetric sideways
        CHECK(norm(dr) < s.maxShift * l0 + 1e-15);
        CHECK(norm(dr) > 1e-3 * s.coefficient * l0 * dt);  // not negligible: the gradient is O(1/l0)
    }
    SECTION("nothing moves on or next to a free surface") {
        lat.x[c][1] += 0.2 * l0;
        lat.refresh();
        lat.view.velocity = u.data();
        std::vector<char> inSystem(lat.x.size(), 1);
        inSystem[c + 1] = 0;  // a neighbour on the surface
        CHECK(norm(shiftDisplacement(c, lat.view, s, dt, inSystem.data())) == 0.0);
    }
    SECTION("next to another phase only the part along the interface is kept") {
        // The rows above the centre's belong to phase 1: the interface is the plane half a spacing above it.
        const double yInterface = lat.x[c][1] + 0.5 * l0;
        for (std::size_t k = 0; k < lat.x.size(); ++k)
            if (lat.x[k][1] > yInterface) lat.phase[k] = 1;
        const Vec<D> site = lat.x[c];
        lat.x[c][1] += 0.2 * l0;  // pushed towards the interface: the whole shift would be across it
        lat.refresh();
        lat.view.velocity = u.data();
        CHECK(norm(shiftDisplacement(c, lat.view, s, dt, nullptr)) < 1e-9 * l0);
        lat.x[c] = site;
        lat.x[c][0] += 0.2 * l0;  // pushed along it: the shift back is kept, nearly whole
        lat.refresh();
        lat.view.velocity = u.data();
        const Vec<D> along = shiftDisplacement(c, lat.view, s, dt, nullptr);
        std::fill(lat.phase.begin(), lat.phase.end(), 0);
        lat.refresh();
        lat.view.velocity = u.data();
        const Vec<D> alone = shiftDisplacement(c, lat.view, s, dt, nullptr);
        CHECK(along[0] < 0);
        CHECK(along[0] < 0.9 * alone[0]);
        CHECK(std::abs(along[1]) < 0.1 * std::abs(along[0]));
    }
    SECTION("the shift is capped at maxShift l0") {
        lat.x[c][1] += 0.3 * l0;
        lat.refresh();
        for (auto& v : u) v[0] = 1e4;
        lat.view.velocity = u.data();
        CHECK_THAT(norm(shiftDisplacement(c, lat.view, s, dt, nullptr)), Catch::Matchers::WithinRel(s.maxShift * l0, 1e-12));
    }
}
