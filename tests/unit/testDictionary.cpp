// Every malformed input ends in one InputError naming the file and the key.
#include "CaseFixture.hpp"
#include "caseIO/CaseSettings.hpp"
#include "core/Error.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <regex>

using namespace mmps;
using mmps::test::CaseFixture;

namespace {
// Replaces `file` of the dam-break case with `text`, reads the case, returns the error message ("" if none).
std::string errorOf(const std::string& file, const std::string& text) {
    auto files = mmps::test::damBreakDictionaries();
    files[file] = text;
    CaseFixture c(files);
    try {
        (void)readCase(c.dir());
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
} // namespace

TEST_CASE("a valid case reads, with its defaults", "[unit][dictionary]") {
    CaseFixture c;
    const CaseSettings s = readCase(c.dir());
    CHECK(s.generate.dimension == 2);
    CHECK(s.generate.spacing == 0.02);
    CHECK(s.physics.phases.size() == 1);
    CHECK(s.physics.phases[0].name == "water");
    CHECK(s.control.maxCourant == 0.2);
    CHECK(s.schemes.reLaplacian == 3.1);
    CHECK(s.solution.tolerance == 1e-10);
    CHECK(s.generate.boundary[0][0] == BoundaryType::noSlip);
    CHECK(s.schemes.viscosityPressurePredictor);
    // the implicit viscous solve: the pressure's defaults, but a diagonal preconditioner (CaseSettings.cpp)
    const SolutionSettings v = readSolution(c.dir(), "viscosity");
    CHECK(v.preconditioner == "diagonal");
    CHECK(v.solver == "CG");
    CHECK(readSolution(c.dir()).preconditioner == "IC0");
    CHECK(readSolution(c.dir()).ordering == "natural");
}

TEST_CASE("phases keep their document order", "[unit][dictionary]") {
    const std::string props = "gravity: [0, -1]\nphases:\n  zeta: {rho: 1, mu: 0}\n  alpha: {rho: 2, mu: 0}\n  mid: {rho: 3, mu: 0}\n";
    CaseFixture c;
    c.write("constant/physicalProperties", props);
    const PhysicalProperties p = readPhysicalProperties(c.dir(), 2);
    REQUIRE(p.phases.size() == 3);
    CHECK(p.phases[0].name == "zeta");
    CHECK(p.phases[1].name == "alpha");
    CHECK(p.phases[2].name == "mid");
}

TEST_CASE("dictionary errors name file, key and what was expected", "[unit][dictionary]") {
    const std::string gen = "system/generateDict", ctl = "system/controlDict", props = "constant/physicalProperties";
    const std::string domain = "domain:\n  min: [0, 0]\n  max: [0.4, 0.3]\n";
    const std::string region = "regions:\n  - {type: box, min: [0, 0], max: [0.1, 0.2], phase: water}\n";

    SECTION("YAML syntax error, with its line") {
        const std::string e = errorOf(ctl, "endTime: 1\ndeltaT: [0.1\nwriteInterval: 1\n");
        CHECK(contains(e, "system/controlDict"));
        CHECK(contains(e, "YAML syntax error"));
        CHECK(contains(e, "line"));
    }
    SECTION("unknown (misspelt) key, with a suggestion") {
        const std::string e = errorOf(ctl, "endTime: 1\ndeltaT: 0.1\nwriteIntervall: 1\n");
        CHECK(contains(e, "system/controlDict: key 'writeIntervall' (line 3): unknown key; did you mean 'writeInterval'?"));
    }
    SECTION("wrong type") {
        const std::string e = errorOf(ctl, "endTime: soon\ndeltaT: 0.1\nwriteInterval: 1\n");
        CHECK(contains(e, "key 'endTime' (line 1): expected a number, got 'soon'"));
    }
    SECTION("missing required key") {
        const std::string e = errorOf(ctl, "endTime: 1\nwriteInterval: 1\n");
        CHECK(contains(e, "system/controlDict: key 'deltaT'"));
        CHECK(contains(e, "required key is missing"));
    }
    SECTION("spacing <= 0") {
        CHECK(contains(errorOf(gen, "spacing: 0\n" + domain + region), "key 'spacing' (line 1): expected a number > 0"));
        CHECK(contains(errorOf(gen, "spacing: -0.1\n" + domain + region), "key 'spacing'"));
    }
    SECTION("negative density or viscosity") {
        CHECK(contains(errorOf(props, "gravity: [0, -9.81]\nphases:\n  water: {rho: -1000, mu: 1.0e-3}\n"),
                       "key 'phases.water.rho' (line 3): expected a number > 0"));
        CHECK(contains(errorOf(props, "gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: -1}\n"),
                       "key 'phases.water.mu' (line 3): expected a number >= 0"));
    }
    SECTION("endTime < 0 and writeInterval <= 0") {
        CHECK(contains(errorOf(ctl, "endTime: -1\ndeltaT: 0.1\nwriteInterval: 1\n"), "key 'endTime' (line 1): expected a number >= 0"));
        CHECK(contains(errorOf(ctl, "endTime: 1\ndeltaT: 0.1\nwriteInterval: 0\n"), "key 'writeInterval' (line 3): expected a number > 0"));
    }
    SECTION("gravity of the wrong dimension") {
        const std::string e = errorOf(props, "gravity: [0, -9.81, 0]\nphases:\n  water: {rho: 1000, mu: 1.0e-3}\n");
        CHECK(contains(e, "constant/physicalProperties: key 'gravity' (line 1): expected 2 components"));
    }
    SECTION("region outside the domain") {
        const std::string e = errorOf(gen, "spacing: 0.02\n" + domain +
                                                "regions:\n  - {type: circle, centre: [0.38, 0.1], radius: 0.05, phase: water}\n");
        CHECK(contains(e, "key 'regions[0]' (line 6): region reaches outside the domain"));
    }
    SECTION("unknown phase in a region") {
        const std::string e = errorOf(gen, "spacing: 0.02\n" + domain +
                                                "regions:\n  - {type: box, min: [0, 0], max: [0.1, 0.2], phase: oil}\n");
        CHECK(contains(e, "key 'regions[0].phase'"));
        CHECK(contains(e, "unknown phase 'oil'"));
        CHECK(contains(e, "(the phases of constant/physicalProperties: water)"));
        const std::string near = errorOf(gen, "spacing: 0.02\n" + domain +
                                                   "regions:\n  - {type: box, min: [0, 0], max: [0.1, 0.2], phase: watr}\n");
        CHECK(contains(near, "unknown phase 'watr'; did you mean 'water'?"));
    }
    SECTION("wrong shape for the dimension") {
        CHECK(contains(errorOf(gen, "spacing: 0.02\n" + domain + "regions:\n  - {type: sphere, centre: [0.1, 0.1], radius: 0.05, phase: water}\n"),
                       "a sphere is 3D; use circle"));
        CHECK(contains(errorOf(gen, "spacing: 0.02\n" + domain + "regions:\n  - {type: ellipsoid, centre: [0.1, 0.1], semiAxes: [0.05, 0.02], phase: water}\n"),
                       "an ellipsoid is 3D; use ellipse"));
    }
    SECTION("ellipse and polygon geometry") {
        CHECK(contains(errorOf(gen, "spacing: 0.02\n" + domain + "regions:\n  - {type: ellipse, centre: [0.1, 0.1], semiAxes: [0.05], phase: water}\n"),
                       "semiAxes"));
        CHECK(contains(errorOf(gen, "spacing: 0.02\n" + domain + "regions:\n  - {type: ellipse, centre: [0.1, 0.1], semiAxes: [0.05, 0], phase: water}\n"),
                       "expected positive semi-axes"));
        CHECK(contains(errorOf(gen, "spacing: 0.02\n" + domain + "regions:\n  - {type: polygon, vertices: [[0, 0], [0.1, 0]], phase: water}\n"),
                       "at least 3 points"));
        CHECK(contains(errorOf(gen, "spacing: 0.02\n" + domain + "regions:\n  - {type: polygon, vertices: [[0, 0], [0.1, 0], [0.2, 0]], phase: water}\n"),
                       "enclose no area"));
        CHECK(contains(errorOf(gen, "spacing: 0.02\n" + domain + "regions:\n  - {type: polygon, vertices: [[0, 0], [0.1, 0], [0.1, 9]], phase: water}\n"),
                       "outside the domain"));
    }
    SECTION("unknown choice") {
        CHECK(contains(errorOf(ctl, "endTime: 1\ndeltaT: 0.1\nwriteInterval: 1\nbackend: gpu\n"),
                       "key 'backend' (line 4): expected one of cpu, cuda, auto, got 'gpu'"));
    }
    SECTION("missing file") {
        CaseFixture c;
        c.remove("system/mpsSolution");
        try {
            (void)readCase(c.dir());
            FAIL("no error");
        } catch (const InputError& e) {
            CHECK(contains(e.what(), "system/mpsSolution: file not found"));
        }
    }
}

TEST_CASE("bubbleLattice regions: reproducible, inside the lattice box, never closer than minGap", "[unit][dictionary]") {
    auto files = test::damBreakDictionaries();
    files["constant/physicalProperties"] =
        "gravity: [0, -9.81]\nphases:\n  heavy: {rho: 1000, mu: 0.007}\n  light: {rho: 800, mu: 0.0065}\n";
    const std::string lattice =
        "spacing: 0.25e-3\ndomain: {min: [0, 0], max: [0.0266, 0.0266]}\nregions:\n"
        "  - {type: box, min: [0, 0], max: [0.0266, 0.0266], phase: heavy}\n"
        "  - {type: bubbleLattice, min: [0, 0], max: [0.0266, 0.0181], counts: [6, 6], radius: 1.0e-3,\n"
        "     radiusJitter: 0.5, positionJitter: 0.5, seed: SEED, minGap: 1.0, phase: light}\n";
    auto read = [&](const std::string& seed) {
        files["system/generateDict"] = std::regex_replace(lattice, std::regex("SEED"), seed);
        CaseFixture c(files);
        return readCase(c.dir()).generate.regions;
    };
    const auto a = read("2013"), b = read("2013"), other = read("7");
    REQUIRE(a.size() == 37);  // the box and 36 circles
    const double gap = 1.0 * 0.25e-3;
    bool differs = false;
    for (std::size_t i = 1; i < a.size(); ++i) {
        CHECK(a[i].type == "circle");
        CHECK(a[i].phase == 1);
        CHECK(a[i].centre == b[i].centre);  // same seed, same bubbles
        CHECK(a[i].radius == b[i].radius);
        differs = differs || a[i].centre != other[i].centre;
        CHECK(a[i].radius >= 0.5e-3);
        CHECK(a[i].radius <= 1.5e-3);
        for (int k = 0; k < 2; ++k) {
            CHECK(a[i].centre[k] - a[i].radius >= -1e-12 + gap);
            CHECK(a[i].centre[k] + a[i].radius <= (k == 0 ? 0.0266 : 0.0181) - gap + 1e-12);
        }
        for (std::size_t j = 1; j < i; ++j) {
            const double d = std::hypot(a[i].centre[0] - a[j].centre[0], a[i].centre[1] - a[j].centre[1]);
            CHECK(d >= a[i].radius + a[j].radius + gap - 1e-12);
        }
    }
    CHECK(differs);  // another seed, other bubbles
}

TEST_CASE("mpsSchemes: gamma and densityRelaxationTime exclude each other, and the time is positive", "[unit][dictionary]") {
    const std::string schemes = "system/mpsSchemes";
    const std::string both = errorOf(schemes, "gamma: 0.01\ndensityRelaxationTime: 0.1\n");
    CHECK(contains(both, "system/mpsSchemes: key 'densityRelaxationTime' (line 2)"));
    CHECK(contains(both, "not both"));
    CHECK(contains(errorOf(schemes, "densityRelaxationTime: 0\n"), "expected a time in seconds > 0"));
    CHECK(errorOf(schemes, "densityRelaxationTime: 0.1\n").empty());
    auto files = mmps::test::damBreakDictionaries();
    files[schemes] = "densityRelaxationTime: 0.05\n";
    CaseFixture c(files);
    const SchemeSettings s = readCase(c.dir()).schemes;
    CHECK(s.gammaAt(1e-3) == Approx(0.02));
    CHECK(s.gammaAt(0.1) == 1.0);
}

namespace {
// A choice key of system/mpsSchemes: a misspelt value is an error naming the key and its choices; the default
// applies without the key and `chosen` (a dictionary text setting the other choice) reads back.
template <class Field>
void checkSchemeChoice(const std::string& misspelt, const std::string& expectedError, const std::string& chosen,
                       Field field, const std::string& defaultValue, const std::string& chosenValue) {
    const std::string schemes = "system/mpsSchemes";
    CHECK(contains(errorOf(schemes, misspelt), expectedError));
    CHECK(errorOf(schemes, chosen).empty());
    auto files = mmps::test::damBreakDictionaries();
    CaseFixture plain(files);
    CHECK(field(readCase(plain.dir()).schemes) == defaultValue);
    files[schemes] = chosen;
    CaseFixture set(files);
    CHECK(field(readCase(set.dir()).schemes) == chosenValue);
}
} // namespace

TEST_CASE("mpsSchemes: sourceKernel is eq9 (default) or wendland", "[unit][dictionary]") {
    checkSchemeChoice("sourceKernel: wendlnd\n",
                      "key 'sourceKernel' (line 1): expected one of eq9, wendland, got 'wendlnd'",
                      "sourceKernel: wendland\n", [](const SchemeSettings& s) { return s.sourceKernel; }, "eq9",
                      "wendland");
}

TEST_CASE("mpsSchemes: viscosity.stress is laplacian (default) or full", "[unit][dictionary]") {
    checkSchemeChoice("viscosity:\n  stress: ful\n",
                      "key 'viscosity.stress' (line 2): expected one of laplacian, full, got 'ful'",
                      "viscosity:\n  stress: full\n", [](const SchemeSettings& s) { return s.viscosityStress; },
                      "laplacian", "full");
}

TEST_CASE("mpsSchemes: viscosity.interfaceMean is harmonic (default) or arithmetic", "[unit][dictionary]") {
    checkSchemeChoice("viscosity:\n  interfaceMean: harmonc\n",
                      "key 'viscosity.interfaceMean' (line 2): expected one of harmonic, arithmetic, got 'harmonc'",
                      "viscosity:\n  interfaceMean: arithmetic\n",
                      [](const SchemeSettings& s) { return s.viscosityInterfaceMean; }, "harmonic", "arithmetic");
}
