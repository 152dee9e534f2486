// mmpsGenerate: fills a case with particles from system/generateDict and writes 0/particles.vtu.
#include "caseIO/CaseSettings.hpp"
#include "core/Application.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "output/ParticleIO.hpp"
#include "preprocessing/ParticleGenerator.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace mmps;
namespace fs = std::filesystem;

template <int D>
int generate(const std::string& caseDir, const GenerateSettings& g, const SchemeSettings& sch, const PhysicalProperties& phys) {
    const LatticeBox box = latticeBox(g, sch);
    const ParticleSet<D> ps = generateCheckedParticles<D>(g, sch, phys);
    std::vector<std::size_t> perPhase(phys.phases.size(), 0);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == fluidKind) ++perPhase[ps.phase[i]];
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
    // A run's later time directories continue the particles just replaced: say so, since particles.pvd lists them
    // beside the new 0/ and a start from latestTime would take them up.
    std::vector<std::string> later;
    for (const auto& [name, t] : listTimes(caseDir))
        if (t > 0) later.push_back(name);
    if (!later.empty())
        log::warning(std::to_string(later.size()) + " later time director" + (later.size() > 1 ? "ies (" : "y (") +
                     timeRangeText(later) + ") of case '" + caseDir +
                     "' are from a run of the particles replaced now: particles.pvd still lists them and startFrom "
                     "latestTime would restart from them; remove them (Allclean, or cleanCase in an Allrun) before "
                     "a run from 0");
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
