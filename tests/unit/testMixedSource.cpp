// The mixed PPE source of Eq. (10) as a relaxation of the number-density error. With u^{n+1} = u* - dt grad P / rho
// and Eq. (10), div u^{n+1} = gamma (div u* + (n* - n0) / (n0 dt)): every step takes back gamma of the error, so a
// fixed gamma relaxes it with the time constant dt / gamma, and mpsSchemes densityRelaxationTime (gamma = dt / tau
// in every step) with tau whatever the step.
#include "CaseFixture.hpp"
#include "Lattice.hpp"
#include "caseIO/CaseSettings.hpp"
#include "models/PressureGradient.hpp"
#include "preprocessing/ParticleGenerator.hpp"
#include "timeStepping/SemiImplicitSolver.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

using namespace mmps;
using mmps::test::CaseFixture;

namespace {

// A water block at rest without gravity, its particles pushed 1.5 % towards its centre (number density above n0),
// left to expand for 0.06 s at a fixed step. Returns the mean number-density error (n* - n0)/n0 of the block's
// interior (farther than 3 l0 from its edges) at the end, over the same at the start.
double remainingDensityError(const std::string& schemes, double dt) {
    auto files = mmps::test::damBreakDictionaries();
    files["system/generateDict"] = "spacing: 0.02\ndomain: {min: [0, 0], max: [0.8, 0.8]}\nregions:\n"
                                   "  - {type: box, min: [0.2, 0.2], max: [0.6, 0.6], phase: water}\n";
    files["constant/physicalProperties"] = "gravity: [0, 0]\nphases:\n  water: {rho: 1000, mu: 1.0e-3}\n";
    files["system/mpsSchemes"] = schemes;
    CaseFixture c(files);
    const CaseSettings s = readCase(c.dir());
    ParticleSet<2> ps = generateParticles<2>(s.generate, latticeBox(s.generate, s.schemes));
    const Vec<2> centre{{0.4, 0.4}};
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == fluidKind) ps.position[i] = centre + (ps.position[i] - centre) * 0.985;
    SemiImplicitSolver<2> solver(s, ps, 0.0);
    const double l0 = 0.02, n0 = solver.constants().n0G;
    auto interiorError = [&] {
        const ParticleSet<2>& p = solver.particles();
        const std::vector<double>& n = solver.numberDensity();
        double sum = 0;
        int count = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.kind[i] != fluidKind) continue;
            const Vec<2> d = p.position[i] - centre;
            if (std::abs(d[0]) > 0.2 - 3 * l0 || std::abs(d[1]) > 0.2 - 3 * l0) continue;
            sum += (n[i] - n0) / n0, ++count;
        }
        return sum / count;
    };
    solver.advance(dt);  // n* of the first step: the compressed start
    const double start = interiorError();
    const int steps = int(std::lround(0.06 / dt));
    for (int k = 1; k < steps; ++k) solver.advance(dt);
    return interiorError() / start;
}

} // namespace

TEST_CASE("mixed source: the density error relaxes as dt / gamma, or with densityRelaxationTime whatever dt",
          "[unit][solver]") {
    // Without collision and the stabilising term of Eq. (12), which add their own repulsion between compressed particles
    // (with the term: 0.436 and 0.421 below, 3.5 % apart).
    const std::string base = "collision: {enabled: false}\npressureGradient: {stabilisingTerm: false}\n";
    // fixed gamma: the decay per step is the same, so halving dt doubles the decay per unit time
    const double gammaCoarse = remainingDensityError(base + "gamma: 0.02\n", 2e-3);
    const double gammaFine = remainingDensityError(base + "gamma: 0.02\n", 1e-3);
    // densityRelaxationTime 0.1 s: gamma 0.02 at dt 2e-3, 0.01 at 1e-3
    const double tauCoarse = remainingDensityError(base + "densityRelaxationTime: 0.1\n", 2e-3);
    const double tauFine = remainingDensityError(base + "densityRelaxationTime: 0.1\n", 1e-3);
    INFO("remaining error after 0.06 s: gamma 0.02 at dt 2e-3 " << gammaCoarse << ", at 1e-3 " << gammaFine
         << "; tau 0.1 s at dt 2e-3 " << tauCoarse << ", at 1e-3 " << tauFine << "; exp(-0.6) = " << std::exp(-0.6));
    CHECK(tauCoarse == Approx(gammaCoarse).epsilon(1e-12));  // the same gamma in every step
    CHECK(gammaFine < 0.75 * gammaCoarse);                    // exp(-1.2) against exp(-0.6) in the continuous limit
    CHECK(std::abs(tauFine - tauCoarse) < 0.01 * tauCoarse);  // the same relaxation in time (measured 0.1 % apart)
    // exp(-t / tau') with tau' = 0.075 s measured, not the 0.1 s of the derivation: the number density follows the
    // particles' motion faster than the divergence of Eq. (6) says. With the kernel of Eq. (9), -r dW/dr = W + 1, so a
    // uniform expansion changes n by (n0 + N)/(D n0) times div u (N neighbours): 1.42 at r_e = 2.1 in 2D, tau' = 0.07 s.
    // Bounds: tau' between 0.6 and 1 tau.
    CHECK(tauFine > std::exp(-0.06 / 0.06));
    CHECK(tauFine < std::exp(-0.06 / 0.1));
}

TEST_CASE("freeSurface.densityPart: awayFromSurface finds the particles whose support the surface cuts",
          "[unit][solver]") {
    // A 20 x 20 lattice whose top row is the free surface (out of the PPE, p = 0): the rows within re = 2.1 l0 below
    // it are beside the surface, those farther are not; a dummy (carries no pressure) out of the system does not count.
    const double l0 = 0.01, re = 2.1 * l0;
    mmps::test::Lattice<2> lat(20, l0, re, 0.0);
    std::vector<char> inSystem(lat.x.size(), 1);
    for (std::size_t i = 0; i < lat.x.size(); ++i) {
        if (lat.x[i][1] > 18.5 * l0) inSystem[i] = 0;                  // the surface row
        if (lat.x[i][0] < 0.5 * l0) lat.kind[i] = dummyKind, inSystem[i] = 0;  // a dummy column at x = 0
    }
    lat.refresh();
    int beside = 0;
    for (std::size_t i = 0; i < lat.x.size(); ++i) {
        if (!inSystem[i]) continue;
        const double depth = 19 * l0 - lat.x[i][1];  // rows below the surface, in metres
        const bool expected = depth <= re + 1e-12;
        CHECK(besideFreeSurface<2>(int(i), lat.view, inSystem.data(), re) == expected);
        beside += expected;
    }
    CHECK(beside == 2 * 19);  // the two rows below the surface, the dummy column left out
}
