// mmpsSolver: runs the semi-implicit MPS solver on a case from its first time directory.
#include "caseIO/CaseSettings.hpp"
#include "core/Application.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "output/ParticleIO.hpp"
#include "timeStepping/SemiImplicitSolver.hpp"

#include <cstdio>
#include <filesystem>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace mmps;
namespace fs = std::filesystem;

template <int D>
int solve(const CaseSettings& s) {
    const auto times = listTimes(s.caseDir);
    if (times.empty())
        throw InputError("0/particles.vtu", "", 0, "no time directory with particles in the case; run mmpsGenerate first");
    const auto& [startName, startTime] = times.front();
    ParticleSet<D> ps = readParticles<D>((fs::path(s.caseDir) / startName / "particles.vtu").string());
    SemiImplicitSolver<D> solver(s, std::move(ps), startTime);

    const auto& p = solver.particles();
    std::printf("  dimension %dD\n  start    t = %s (%s/particles.vtu)\n", D, timeName(startTime).c_str(), startName.c_str());
    std::printf("  particles %zu: fluid %zu, wall %zu, dummy %zu\n", p.size(), p.count(fluidKind), p.count(wallKind),
                p.count(dummyKind));
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    std::printf("  backend  cpu (OpenMP, %d threads)\n  models   %s\n", threads, solver.models().describe().c_str());
    const MpsConstants& c = solver.constants();
    std::printf("  kernel   re = %.3g l0 (n0 = %.6g, N0 = %d), re_lap = %.3g l0 (n0 = %.6g, lambda = %.6g l0^2)\n\n",
                c.reG / c.l0, c.n0G, c.neighboursG, c.reL / c.l0, c.n0L, c.lambdaL / (c.l0 * c.l0));
    std::fflush(stdout);
    solver.run();
    return 0;
}

int main(int argc, char** argv) {
    return runApplication("mmpsSolver", [&] {
        Arguments args(argc, argv, {"-case"}, {}, "[-case DIR]");
        const std::string caseDir = args.caseDir();
        printHeader("mmpsSolver", caseDir);
        // Read and check every dictionary (defaults go to the log) before anything is written.
        const CaseSettings s = readCase(caseDir);
        if (s.control.backend == "cuda")
            throw InputError("system/controlDict", "backend", 0,
                             "'cuda' needs the CUDA backend, which this build does not have; use cpu or auto");
#ifdef _OPENMP
        if (s.control.threads > 0) omp_set_num_threads(s.control.threads);
#endif
        if (s.control.backend == "auto") log::info("  backend auto: no CUDA backend in this build, running on the CPU");
        return s.generate.dimension == 2 ? solve<2>(s) : solve<3>(s);
    });
}
