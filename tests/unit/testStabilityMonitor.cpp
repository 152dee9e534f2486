// postProcessing/stability.csv across a restart (lib/timeStepping/StabilityMonitor).
#include "timeStepping/StabilityMonitor.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

using namespace mmps;
namespace fs = std::filesystem;

TEST_CASE("A restart keeps the stability rows of the steps before it, the stop step's included", "[stability]") {
    const fs::path dir = fs::temp_directory_path() / "mmpsStabilityMonitorTest";
    fs::remove_all(dir);
    fs::create_directories(dir / "postProcessing");
    // A run stopped by a signal at step 104, t = 0.45342976969662063: its row's time, printed with 8 digits, reads
    // 0.45342977, above the stop time; the rows after it are of a run that went on past the stop.
    {
        std::ofstream f(dir / "postProcessing" / "stability.csv");
        f << "time,step,dt,ppe_iterations,ppe_residual,ppe_converged,max_speed,speed_bound,min_distance_l0,stranded,"
             "volume_gas,volume_change_gas\n"
          << "0.45100001,103,0.0024,20,1e-09,1,0.3,2,0.8,0,0.1,0\n"
          << "0.45342977,104,0.0024,20,1e-09,1,0.3,2,0.8,0,0.1,0\n"
          << "0.45583,105,0.0024,20,1e-09,1,0.3,2,0.8,0,0.1,0\n";
    }
    { StabilityMonitor monitor(dir.string(), {"gas"}, 2.0, 0.45342976969662063, 104); }
    std::ifstream in(dir / "postProcessing" / "stability.csv");
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    CHECK(s.find("0.45100001,103,") != std::string::npos);
    CHECK(s.find("0.45342977,104,") != std::string::npos);
    CHECK(s.find(",105,") == std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("Speeds over the bound: a warning where they keep rising, a note where they fall back", "[stability]") {
    const fs::path dir = fs::temp_directory_path() / "mmpsStabilityMonitorSpeeds";
    fs::remove_all(dir);
    const auto run = [&](const std::function<double(int)>& speed) {
        StabilityMonitor monitor(dir.string(), {"water"}, 1.0, 0.0, 0);
        for (int k = 0; k < 100; ++k) {
            StabilityRecord r;
            r.time = 0.01 * (k + 1), r.step = k + 1, r.dt = 0.01, r.ppeConverged = true;
            r.maxSpeed = speed(k), r.minDistance = 0.8, r.phaseVolume = {1.0};
            monitor.record(r);
        }
        return std::make_pair(monitor.warnings("advice").size(), monitor.notes().size());
    };
    // an impact: over the bound from step 40 to 70, then back under it
    CHECK(run([](int k) { return k >= 40 && k < 70 ? 1.4 : 0.8; }) == std::make_pair(std::size_t(0), std::size_t(1)));
    // slow divergence: over the bound from step 40 on, and rising to the end
    CHECK(run([](int k) { return k >= 40 ? 1.0 + 0.01 * k : 0.8; }) == std::make_pair(std::size_t(1), std::size_t(0)));
    // never over it
    CHECK(run([](int) { return 0.5; }) == std::make_pair(std::size_t(0), std::size_t(0)));
    // over the bound and rising when a signal stopped the run: a note (it may be an impact cut short), no warning
    {
        StabilityMonitor monitor(dir.string(), {"water"}, 1.0, 0.0, 0);
        for (int k = 0; k < 100; ++k) {
            StabilityRecord r;
            r.time = 0.01 * (k + 1), r.step = k + 1, r.dt = 0.01, r.ppeConverged = true;
            r.maxSpeed = k >= 40 ? 1.0 + 0.01 * k : 0.8, r.minDistance = 0.8, r.phaseVolume = {1.0};
            monitor.record(r);
        }
        CHECK(monitor.warnings("advice", "", true).empty());
        REQUIRE(monitor.notes(true).size() == 1);
        CHECK(monitor.notes(true)[0].find("still as high when the run was stopped") != std::string::npos);
    }
    fs::remove_all(dir);
}

TEST_CASE("The over-bound note names the phase of the fastest particles", "[stability]") {
    // a dam break in a closed tank of air: at the impact the fastest particles are the air squeezed out of the wedge
    const fs::path dir = fs::temp_directory_path() / "mmpsStabilityMonitorPhases";
    fs::remove_all(dir);
    std::vector<std::string> notes;
    {
        StabilityMonitor monitor(dir.string(), {"air", "water"}, 1.0, 0.0, 0);
        for (int k = 0; k < 100; ++k) {
            StabilityRecord r;
            r.time = 0.01 * (k + 1), r.step = k + 1, r.dt = 0.01, r.ppeConverged = true;
            const bool over = k >= 40 && k < 70;
            r.maxSpeed = over ? 3.0 : 0.8, r.maxSpeedPhase = over ? (k < 65 ? 0 : 1) : -1;
            r.minDistance = 0.8, r.phaseVolume = {1.0, 1.0};
            monitor.record(r);
        }
        notes = monitor.notes();
    }
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("the fastest particle of phase air in 25 of them, water in 5") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("A PPE that stops short in many steps ends the run with a warning, a few such steps do not", "[stability]") {
    const fs::path dir = fs::temp_directory_path() / "mmpsStabilityMonitorPpe";
    fs::remove_all(dir);
    const auto warningsWith = [&](int unconverged) {
        StabilityMonitor monitor(dir.string(), {"water"}, 1.0, 0.0, 0);
        for (int k = 0; k < 2000; ++k) {
            StabilityRecord r;
            r.time = 0.01 * (k + 1), r.step = k + 1, r.dt = 0.01, r.ppeConverged = k >= unconverged;
            r.maxSpeed = 0.5, r.minDistance = 0.8, r.phaseVolume = {1.0};
            monitor.record(r);
        }
        return monitor.warnings("advice");
    };
    CHECK(warningsWith(0).empty());
    CHECK(warningsWith(20).empty());  // 1 % of the steps: the next steps make it up
    const std::vector<std::string> w = warningsWith(2000);
    REQUIRE(w.size() == 1);
    CHECK(w[0].find("PPE did not converge in 2000 of 2000 steps") != std::string::npos);
    CHECK(w[0].find("maxIter") != std::string::npos);
    fs::remove_all(dir);
}
