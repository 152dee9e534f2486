// Pressure jump, kernel sampling, energy and density profile (lib/postProcessing/FieldAnalysis) on constructed
// particle sets with known answers.
#include "postProcessing/FieldAnalysis.hpp"
#include "postProcessing/FunctionObjects.hpp"
#include "core/Error.hpp"
#include "output/ParticleIO.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>

using namespace mmps;

namespace {

constexpr double l0 = 0.01;

PhysicalProperties twoPhases(double rhoLiquid, double rhoGas, double sigma, std::vector<double> g) {
    PhysicalProperties p;
    p.gravity = std::move(g);
    p.phases = {{"liquid", rhoLiquid, 1e-3, false}, {"gas", rhoGas, 1e-5, false}};
    p.surfaceTension = {{0, 1, sigma}};
    return p;
}

GenerateSettings box2D(int m) {
    GenerateSettings g;
    g.dimension = 2, g.spacing = l0, g.domainMin = {0, 0}, g.domainMax = {m * l0, m * l0};
    return g;
}

// A lattice filling the m x m box, cell centres (i + 1/2) l0; phase(x) picks each particle's phase.
ParticleSet<2> lattice(int m, const std::function<int(const Vec<2>&)>& phase) {
    ParticleSet<2> ps;
    for (int b = 0; b < m; ++b)
        for (int a = 0; a < m; ++a) {
            const Vec<2> x{(a + 0.5) * l0, (b + 0.5) * l0};
            ps.add(x, Vec<2>::zero(), phase(x), fluidKind);
        }
    return ps;
}

} // namespace

TEST_CASE("pressure jump of a disc at the Laplace pressure is sigma/R against its measured radius", "[fieldAnalysis]") {
    const int m = 60;
    const double R = 15 * l0, sigma = 0.07;
    const Vec<2> c{30 * l0, 30 * l0};
    ParticleSet<2> ps = lattice(m, [&](const Vec<2>& x) { return norm2(x - c) < R * R ? 1 : 0; });
    const double jump = sigma / R;
    for (std::size_t i = 0; i < ps.size(); ++i) ps.pressure[i] = 100.0 + (ps.phase[i] == 1 ? jump : 0.0);
    const PhysicalProperties phys = twoPhases(1000, 1, sigma, {0, 0});
    BubbleSettings s;
    s.phase = 1;
    Vec<2> up{0, 1};
    auto bubbles = findBubbles<2>(ps, l0, up, s);
    REQUIRE(bubbles.size() == 1);
    const auto jumps = pressureJumps<2>(ps, bubbles, phys, 1, l0, 4.0);
    REQUIRE(jumps.size() == 1);
    CHECK(jumps[0].pInside == Approx(100 + jump).epsilon(1e-12));
    CHECK(jumps[0].pOutside == Approx(100).epsilon(1e-12));
    CHECK(jumps[0].inside > 100);
    CHECK(jumps[0].outside > 100);
    // N l0^2 of a lattice disc is within 1 % of pi R^2: the theory within 1 % of sigma/R.
    CHECK(jumps[0].theory == Approx(jump).epsilon(0.01));  // R from N l0^2 of a lattice disc
}

TEST_CASE("pressure jump ignores a linear hydrostatic field through a symmetric shell", "[fieldAnalysis]") {
    const int m = 80;
    const double R = 12 * l0;
    const Vec<2> c{40 * l0, 40 * l0};
    ParticleSet<2> ps = lattice(m, [&](const Vec<2>& x) { return norm2(x - c) < R * R ? 1 : 0; });
    // p = rho g (H - y) in the liquid; the gas at the liquid's pressure at the centroid plus 5 Pa.
    for (std::size_t i = 0; i < ps.size(); ++i)
        ps.pressure[i] = ps.phase[i] == 0 ? 1000 * 9.81 * (m * l0 - ps.position[i][1]) : 1000 * 9.81 * (m * l0 - c[1]) + 5.0;
    BubbleSettings s;
    s.phase = 1;
    auto bubbles = findBubbles<2>(ps, l0, Vec<2>{0, 1}, s);
    const auto jumps = pressureJumps<2>(ps, bubbles, twoPhases(1000, 1, 0.07, {0, -9.81}), 1, l0, 4.0);
    REQUIRE(jumps.size() == 1);
    CHECK(jumps[0].jump == Approx(5.0).margin(0.05));  // 1 % of the jump, against 980 Pa across the shell
}

TEST_CASE("pressure jump takes out the hydrostatic head where a wall cuts the outer shell", "[fieldAnalysis]") {
    const int m = 80;
    const double R = 12 * l0;
    const Vec<2> c{40 * l0, 18 * l0};  // the shell (R + 4 l0 to 2 R + 4 l0) reaches below the floor at y = 0
    ParticleSet<2> ps = lattice(m, [&](const Vec<2>& x) { return norm2(x - c) < R * R ? 1 : 0; });
    // Hydrostatic in both phases (rho 1000 and 100, Hysing case 1's ratio); the gas 5 Pa above the liquid at c.
    const double g = 9.81, H = m * l0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const double y = ps.position[i][1];
        ps.pressure[i] = ps.phase[i] == 0 ? 1000 * g * (H - y) : 1000 * g * (H - c[1]) + 5.0 - 100 * g * (y - c[1]);
    }
    BubbleSettings s;
    s.phase = 1;
    auto bubbles = findBubbles<2>(ps, l0, Vec<2>{0, 1}, s);
    REQUIRE(bubbles.size() == 1);
    const auto jumps = pressureJumps<2>(ps, bubbles, twoPhases(1000, 100, 0.07, {0, -g}), 1, l0, 4.0);
    REQUIRE(jumps.size() == 1);
    CHECK(jumps[0].jump == Approx(5.0).margin(1e-6));  // exact: every particle is referred to the centroid's height
    CHECK(jumps[0].pOutside == Approx(1000 * g * (H - c[1])).epsilon(1e-12));
}

TEST_CASE("kernel sampling is exact for constant fields and for linear ones at lattice-symmetric points", "[fieldAnalysis]") {
    const int m = 30;
    ParticleSet<2> ps = lattice(m, [](const Vec<2>& x) { return x[0] < 15 * l0 ? 0 : 1; });
    for (std::size_t i = 0; i < ps.size(); ++i) {
        ps.pressure[i] = 2.0 + 3.0 * ps.position[i][0] - 5.0 * ps.position[i][1];
        ps.velocity[i] = Vec<2>{1.5, -0.5};
    }
    const PhysicalProperties phys = twoPhases(1000, 1, 0.07, {0, 0});
    // A particle site and a cell corner: both symmetric under the lattice's reflections.
    const std::vector<Vec<2>> points = {{7.5 * l0, 10.5 * l0}, {22 * l0, 12 * l0}, {-20 * l0, 5 * l0}};
    const SampledFields<2> f = sampleFields<2>(ps, phys, points, 2.1 * l0);
    REQUIRE(f.names == std::vector<std::string>{"pressure", "u", "v", "density", "alpha.liquid", "alpha.gas"});
    for (int p = 0; p < 2; ++p) {
        const Vec<2>& x = points[p];
        CHECK(f.values[p][0] == Approx(2.0 + 3.0 * x[0] - 5.0 * x[1]).epsilon(1e-12));
        CHECK(f.values[p][1] == Approx(1.5));
        CHECK(f.values[p][2] == Approx(-0.5));
    }
    CHECK(f.values[0][3] == Approx(1000));  // inside the liquid
    CHECK(f.values[0][4] == Approx(1.0));
    CHECK(f.values[1][5] == Approx(1.0));   // inside the gas
    CHECK(std::isnan(f.values[2][0]));       // outside every particle's reach
}

TEST_CASE("energy: the separated state at rest is the lowest, kinetic energy is m u^2 / 2", "[fieldAnalysis]") {
    const int m = 40;
    const GenerateSettings g = box2D(m);
    const PhysicalProperties phys = twoPhases(1000, 1, 0.07, {0, -9.81});
    // Liquid below y = 10 l0, gas above: the fully separated state.
    ParticleSet<2> separated = lattice(m, [](const Vec<2>& x) { return x[1] < 10 * l0 ? 0 : 1; });
    const MechanicalEnergy e = mechanicalEnergy<2>(separated, phys, g);
    CHECK(e.kinetic == 0);
    // Lattice sites at cell centres: the particle sum is the continuous integral exactly.
    CHECK(e.potential == Approx(e.lowest).epsilon(1e-12));
    // A gas layer below the liquid has more potential energy than the lowest state.
    ParticleSet<2> inverted = lattice(m, [](const Vec<2>& x) { return x[1] < 30 * l0 ? 1 : 0; });
    const MechanicalEnergy ei = mechanicalEnergy<2>(inverted, phys, g);
    CHECK(ei.lowest == Approx(e.lowest).epsilon(1e-12));
    CHECK(ei.potential > e.lowest);
    // The difference: liquid (10 rows) raised by 30 rows, gas (30 rows) lowered by 10 rows.
    const double section = m * l0, hl = 10 * l0, hg = 30 * l0;
    CHECK(ei.potential - e.lowest == Approx(9.81 * section * (1000 * hl * hg - 1 * hg * hl)).epsilon(1e-9));
    for (auto& u : separated.velocity) u = Vec<2>{0.3, 0.4};
    const double mass = (1000 * 10 + 1 * 30) * m * l0 * l0;
    CHECK(mechanicalEnergy<2>(separated, phys, g).kinetic == Approx(0.5 * mass * 0.25).epsilon(1e-12));
}

TEST_CASE("density profile of the separated state equals the separated profile", "[fieldAnalysis]") {
    const int m = 40;
    const GenerateSettings g = box2D(m);
    const PhysicalProperties phys = twoPhases(1000, 1, 0.07, {0, -9.81});
    ParticleSet<2> ps = lattice(m, [](const Vec<2>& x) { return x[1] < 10 * l0 ? 0 : 1; });
    const DensityProfile p = densityProfile<2>(ps, phys, g, l0);
    REQUIRE(p.height.size() == std::size_t(m));
    for (int b = 0; b < m; ++b) {
        CHECK(p.density[b] == Approx(b < 10 ? 1000 : 1));
        CHECK(p.separated[b] == Approx(b < 10 ? 1000 : 1));
        CHECK(p.particles[b] == m);
    }
}

TEST_CASE("post-processing errors name the phase or the missing time directories", "[fieldAnalysis]") {
    const PhysicalProperties phys = twoPhases(1000, 1, 0.07, {0, -9.81});
    CHECK(dispersedPhase(phys, "", "option -phase") == 1);  // the lightest
    CHECK(dispersedPhase(phys, "liquid", "option -phase") == 0);
    try {
        dispersedPhase(phys, "oil", "option -phase");
        FAIL("no error for an unknown phase");
    } catch (const InputError& e) {
        const std::string m = e.what();
        CHECK(m.find("option -phase") != std::string::npos);
        CHECK(m.find("'oil'") != std::string::npos);
        CHECK(m.find("liquid, gas") != std::string::npos);
    }
    const std::string empty = (std::filesystem::temp_directory_path() / "mmpsNoTimes").string();
    std::filesystem::create_directories(empty);
    try {
        selectTimes(empty, "");
        FAIL("no error for a case without time directories");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("has no time directory") != std::string::npos);
    }
    std::filesystem::remove_all(empty);
}
