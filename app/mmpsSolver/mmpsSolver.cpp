// mmpsSolver: runs the semi-implicit MPS solver on a case from its first time directory.
#include "caseIO/CaseSettings.hpp"
#include "caseIO/Dictionary.hpp"
#include "core/Application.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "output/CsvFile.hpp"
#include "output/ParticleIO.hpp"
#include "output/RunState.hpp"
#include "preprocessing/ParticleGenerator.hpp"
#include "backends/cuda/DeviceStep.hpp"
#include "timeStepping/SemiImplicitSolver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <thread>
#include <fstream>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace mmps;
namespace fs = std::filesystem;

// Numeric directories without a particles.vtu: an interrupted write (the rename never happened).
void reportIncompleteTimes(const std::string& caseDir) {
    for (const auto& e : fs::directory_iterator(caseDir)) {
        if (!e.is_directory()) continue;
        const std::string name = e.path().filename().string();
        char* end = nullptr;
        std::strtod(name.c_str(), &end);
        if (end != name.c_str() && *end == '\0' && !fs::exists(e.path() / "particles.vtu"))
            log::warning("skipping the incomplete time directory " + name + "/ (no particles.vtu: a write was interrupted" +
                         (fs::exists(e.path() / "particles.vtu.new") ? "; its particles.vtu.new holds the state it was writing"
                                                                    : std::string()) + ")");
    }
}

// The start time directory chosen by controlDict startFrom.
std::pair<std::string, double> startDirectory(const CaseSettings& s) {
    reportIncompleteTimes(s.caseDir);
    const auto times = listTimes(s.caseDir);
    if (times.empty())
        throw InputError("0/particles.vtu", "", 0, "no time directory with particles in the case; run mmpsGenerate first");
    if (s.control.startFrom == "latestTime") return times.back();
    if (s.control.startFrom == "startTime") {
        for (const auto& t : times)
            if (std::abs(t.second - s.control.startTime) <= 1e-9 * std::max(1.0, t.second)) return t;
        std::string have;
        for (const auto& t : times) have += (have.empty() ? "" : ", ") + t.first;
        throw InputError("system/controlDict", "startTime", 0,
                         "no time directory " + timeName(s.control.startTime) + " with a particles.vtu (the case has " + have + ")");
    }
    return times.front();
}

// The time directories after the start: from a run that went another way (a restart from an earlier time, after a
// failure or a change). Left in place they would sit in particles.pvd between this run's times, so a restart from
// startTime moves them aside as T.superseded/ (kept, not listed); a first-time start only says they are there.
void setAsideLaterTimes(const CaseSettings& s, const std::string& startName, double startTime) {
    std::vector<std::string> later;
    for (const auto& [name, t] : listTimes(s.caseDir))
        if (t > startTime * (1 + 1e-12) + 1e-300 && name != startName) later.push_back(name);
    if (later.empty()) return;
    const std::string range = timeRangeText(later);
    if (s.control.startFrom != "startTime") {
        log::warning(std::to_string(later.size()) + " time directories after the start time (" + range + ") are from an "
                     "earlier run: they stay in particles.pvd until this run writes the same times (cleanCase removes them)");
        return;
    }
    for (const std::string& name : later) {
        const fs::path to = supersededName((fs::path(s.caseDir) / name).string());
        std::error_code ec;
        fs::rename(fs::path(s.caseDir) / name, to, ec);
        if (ec) throw SolverError("cannot move the later time directory " + name + " aside: " + ec.message());
    }
    log::info("  moved " + std::to_string(later.size()) + " later time directories (" + range + ") aside as <time>.superseded/: "
              "they are from the run before this restart");
    writePvd(s.caseDir);
}

// The generator's checks and the solver's scene checks on the particles the dictionaries generate.
template <int D>
void checkScene(const CaseSettings& s) {
    const ParticleSet<D> ps = generateCheckedParticles<D>(s.generate, s.schemes, s.physics);
    sceneContents<D>(s, ps, latticeBox(s.generate, s.schemes));
}

template <int D>
int solve(const CaseSettings& s) {
    const auto [startName, nameTime] = startDirectory(s);
    const fs::path startDir = fs::path(s.caseDir) / startName;
    ParticleSet<D> ps = readParticles<D>((startDir / "particles.vtu").string());
    try {
        checkParticlesMatchCase<D>(ps, s.generate, s.schemes, s.physics, startName + "/particles.vtu");
    } catch (const InputError& e) {
        // A later time directory of an earlier run: mmpsGenerate replaces 0/ only, and latestTime takes that one again.
        const auto times = listTimes(s.caseDir);
        if (times.empty() || startName == times.front().first) throw;
        throw InputError(std::string(e.what()) + "; the start is " + startName + "/ (startFrom: " + s.control.startFrom +
                         "), an earlier run's time: after mmpsGenerate start with startFrom: firstTime, or run ./Allrun "
                         "(it cleans the case first)");
    }
    RunState state;
    const bool haveState = readRunState(startDir.string(), state);
    // A state of step 0 is a first start's own (the start directory it wrote with restState: equilibrium): no
    // step has been taken from it, so running again is a first start, which recomputes what the dictionaries
    // set (rest pressure, sound speeds, the functions' references) rather than keeping the earlier run's.
    const bool restart = haveState && state.step > 0;
    // The exact time of the state (a directory name keeps 6 digits: 0.1576 for 0.15760000123).
    const double startTime = haveState ? state.time : nameTime;
    if (startTime >= s.control.endTime - 1e-9 * s.control.writeInterval) {
        log::info("  start time " + startName + " is already at endTime " + timeName(s.control.endTime) +
                  ": nothing to run (raise endTime in system/controlDict to go on)");
        return 0;
    }
    SemiImplicitSolver<D> solver(s, std::move(ps), startTime, restart ? &state : nullptr);
    setAsideLaterTimes(s, startName, nameTime);  // once the set-up has accepted the case

    const auto& p = solver.particles();
    std::printf("  dimension %dD\n  start    t = %s (%s/particles.vtu%s)\n", D, timeName(startTime).c_str(), startName.c_str(),
                (restart ? ", restart at step " + std::to_string(state.step) : std::string()).c_str());
    std::printf("  particles %zu: fluid %zu, wall %zu, dummy %zu\n", p.size(), p.count(fluidKind), p.count(wallKind),
                p.count(dummyKind));
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    if (s.control.backend == "cuda")
        std::printf("  backend  cuda (%s)\n  models   %s\n", s.control.backendDevice.c_str(), solver.models().describe().c_str());
    else
        std::printf("  backend  cpu (OpenMP, %d threads)\n  models   %s\n", threads, solver.models().describe().c_str());
    // A shared machine: OpenMP threads that wait for a core at every parallel loop's barrier make each step slower
    // than fewer threads would (a user's restart on 2 threads beside another run: 5.8 times slower than on one).
    // The 1-minute load average only says where to look (it lags: a build just ended reads as load); the cores
    // busy now are measured from /proc/stat over 0.1 s, while this process sleeps.
    if (s.control.backend != "cuda" && threads > 1) {
        double load = 0;
        std::ifstream("/proc/loadavg") >> load;
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        auto cpuTimes = [](long long& idle, long long& total) {
            std::ifstream stat("/proc/stat");
            std::string cpu;
            stat >> cpu;
            idle = total = 0;
            long long v = 0;
            for (int k = 0; k < 10 && stat >> v; ++k) total += v, idle += (k == 3 || k == 4) ? v : 0;
        };
        if (load + threads > cores + 0.5) {
            long long idle0, total0, idle1, total1;
            cpuTimes(idle0, total0);
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
            cpuTimes(idle1, total1);
            const double busy = total1 > total0 ? cores * (1.0 - double(idle1 - idle0) / double(total1 - total0)) : 0.0;
            if (busy > cores - threads + 0.5)
                log::warning("other work keeps " + formatNumber(std::round(10 * busy) / 10) + " of the machine's " +
                             std::to_string(cores) + " cores busy: with " + std::to_string(threads) + " threads this run "
                             "shares cores, which slows every step's parallel loops more than fewer threads would; set "
                             "threads in system/controlDict to the cores that are free");
        }
    }
    const MpsConstants& c = solver.constants();
    std::printf("  kernel   re = %.3g l0 (n0 = %.6g, N0 = %d), re_lap = %.3g l0 (n0 = %.6g, lambda = %.6g l0^2)\n\n",
                c.reG / c.l0, c.n0G, c.neighboursG, c.reL / c.l0, c.n0L, c.lambdaL / (c.l0 * c.l0));
    std::fflush(stdout);
    solver.run();
    return 0;
}

int main(int argc, char** argv) {
    return runApplication("mmpsSolver", [&] {
        Arguments args(argc, argv, {"-case"}, {"-checkDictionaries"}, "[-case DIR] [-checkDictionaries]");
        const std::string caseDir = args.caseDir();
        printHeader("mmpsSolver", caseDir, false);  // its threads: controlDict's, on the backend line
        // Read and check every dictionary (defaults go to the log) before anything is written.
        CaseSettings s = readCase(caseDir);
        // -checkDictionaries: only that, and the scene the dictionaries make (the particles mmpsGenerate would write,
        // in memory): Allrun's cleanCase runs it before it removes any result.
        if (args.has("-checkDictionaries")) {
            if (s.generate.dimension == 2) checkScene<2>(s);
            else checkScene<3>(s);
            std::printf("  the dictionaries of %s are valid\n", caseDir.c_str());
            return 0;
        }
        // backend: cuda needs a device; auto takes one where present and says which.
        std::string device;
        const bool gpu = s.control.backend != "cpu" && cuda::deviceAvailable(device);
        if (s.control.backend == "cuda" && !gpu)
            throw InputError("system/controlDict", "backend", 0,
                             "'cuda' needs a CUDA device, but " + device + "; use cpu, or auto (the GPU where present)");
        if (s.control.backend == "auto")
            log::info(gpu ? "  backend auto: CUDA device " + device : "  backend auto: " + device + "; running on the CPU");
        s.control.backend = gpu ? "cuda" : "cpu";
        s.control.backendDevice = device;
#ifdef _OPENMP
        if (s.control.threads > 0) omp_set_num_threads(s.control.threads);
#endif
        return s.generate.dimension == 2 ? solve<2>(s) : solve<3>(s);
    });
}
