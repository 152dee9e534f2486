// mmpsGenerate: fills a case with particles from system/generateDict and writes 0/particles.vtu.
#include "caseIO/CaseSettings.hpp"
#include "core/Application.hpp"
#include "core/Error.hpp"
#include "output/ParticleIO.hpp"
#include "preprocessing/ParticleGenerator.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

using namespace mmps;
namespace fs = std::filesystem;

// The lattice's sites (walls included) against the int indices and this machine's memory, before any allocation:
// a spacing typed too small otherwise ends in std::bad_alloc, or in swapping, with no word of why.
void checkLatticeFits(const LatticeBox& box) {
    double sites = 1;
    for (int k = 0; k < box.dimension; ++k) sites *= box.cells[k] + 2.0 * box.wallLayers;
    // The solver holds about 1 kB per particle (fields, neighbour grid, the PPE's rows); the generator a tenth.
    const double solverBytes = 1000 * sites;
    const double memory = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
    char buf[320];
    if (sites > 2.0e9 || (memory > 0 && solverBytes > memory)) {
        std::snprintf(buf, sizeof buf, "spacing %g gives %.3g lattice sites with the walls; a run of them needs about %.3g GB "
                      "and this machine has %.3g GB%s: use a coarser spacing", box.spacing, sites, solverBytes / 1e9,
                      memory / 1e9, sites > 2.0e9 ? " (and mmps indexes particles with 32-bit integers, at most 2e9)" : "");
        throw InputError("system/generateDict", "spacing", 0, buf);
    }
}

template <int D>
int generate(const std::string& caseDir, const GenerateSettings& g, const SchemeSettings& sch, const PhysicalProperties& phys) {
    const LatticeBox box = latticeBox(g, sch);
    for (int k = 0; k < D; ++k) {
        const double asked = g.domainMax[k] - g.domainMin[k];
        const double used = box.upper[k] - box.lower[k];
        if (std::abs(asked - used) > 1e-9 * asked)
            std::printf("--> warning: domain extent along %c is %.6g, not a whole number of spacings; using %.6g (%d particles)\n",
                        "xyz"[k], asked, used, box.cells[k]);
    }
    checkLatticeFits(box);
    ParticleSet<D> ps = generateParticles<D>(g, box);
    ps.generated = generationStamp(g, box, phys);
    std::vector<std::size_t> perPhase(phys.phases.size(), 0);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == fluidKind) ++perPhase[ps.phase[i]];
    if (ps.count(fluidKind) == 0)
        throw InputError("system/generateDict", "regions", 0, "no fluid particles: the regions hold no lattice site (spacing too coarse, or all regions empty)");
    // A region that is not empty but holds no particle was not resolved by the spacing; one whose lattice sites
    // carry a volume more than 10 % off its own is resolved poorly (a bubble of a few spacings), and said so.
    int poor = 0;
    for (const Region& r : g.regions) {
        if (r.empty) continue;
        GenerateSettings single = g;
        single.regions = {r};
        const ParticleSet<D> only = generateParticles<D>(single, box);
        if (only.count(fluidKind) == 0)
            throw InputError("system/generateDict", r.where, r.line, "the region holds no lattice site: spacing " +
                                 std::to_string(g.spacing) + " is too coarse to resolve it");
        const double exact = regionVolume(r, D), sites = double(only.count(fluidKind)) * std::pow(g.spacing, D);
        if (exact > 0 && std::abs(sites / exact - 1) > 0.1 && ++poor <= 5)
            std::printf("--> warning: system/generateDict %s (line %d): its %zu lattice sites carry %s of %.4g against "
                        "its %.4g (%+.0f %%): spacing %g resolves it poorly\n", r.where.c_str(), r.line,
                        only.count(fluidKind), D == 2 ? "an area" : "a volume", sites, exact, 100 * (sites / exact - 1), g.spacing);
    }
    if (poor > 5) std::printf("--> warning: %d more regions resolved as poorly\n", poor - 5);
    std::printf("  dimension %dD, spacing %g, %d wall layers (1 wall + %d dummy)\n", D, g.spacing, box.wallLayers,
                box.wallLayers - 1);
    std::printf("  particles %zu: fluid %zu, wall %zu, dummy %zu\n", ps.size(), ps.count(fluidKind), ps.count(wallKind),
                ps.count(dummyKind));
    for (std::size_t k = 0; k < perPhase.size(); ++k)
        std::printf("  phase %zu %-12s %zu particles\n", k, phys.phases[k].name.c_str(), perPhase[k]);
    const fs::path dir = fs::path(caseDir) / "0";
    fs::create_directories(dir);
    writeParticles<D>((dir / "particles.vtu").string(), ps, 0.0);
    writePvd(caseDir);
    std::printf("  wrote %s\n", (dir / "particles.vtu").string().c_str());
    // The solver may have written its run state into 0/ (the rest pressure of restState: equilibrium); it belongs
    // to the particles just replaced, and a start would read it as a restart of them.
    if (fs::remove_all(dir / "uniform") > 0)
        std::printf("  removed %s: the run state of the particles it replaces\n", (dir / "uniform").string().c_str());
    return 0;
}

int main(int argc, char** argv) {
    return runApplication("mmpsGenerate", [&] {
        Arguments args(argc, argv, {"-case"}, {}, "[-case DIR]");
        const std::string caseDir = args.caseDir();
        printHeader("mmpsGenerate", caseDir);
        const int dim = readDimension(caseDir);
        const PhysicalProperties phys = readPhysicalProperties(caseDir, dim);
        const GenerateSettings g = readGenerateDict(caseDir, &phys);
        const SchemeSettings sch = readSchemes(caseDir);
        return dim == 2 ? generate<2>(caseDir, g, sch, phys) : generate<3>(caseDir, g, sch, phys);
    });
}
