// mmpsEnergy: kinetic, potential and mechanical energy of the fluid per written time, and the energy dissipation
// rate of the paper's Eq. (27), R_ED = (E_M - E_0) / (E_0 - E_lowest) in per cent, with E_lowest the phases
// perfectly separated and at rest (lib/postProcessing/FieldAnalysis.hpp). E_0 is the case's first written time,
// whichever times -time selects, so that R_ED is the same for a time however it was chosen.
// Writes postProcessing/energy.csv: time,kinetic,potential,mechanical,lowest,dissipation_rate_percent.
#include "caseIO/CaseSettings.hpp"
#include "core/Application.hpp"
#include "output/CsvFile.hpp"
#include "output/ParticleIO.hpp"
#include "preprocessing/ParticleGenerator.hpp"
#include "postProcessing/FieldAnalysis.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

using namespace mmps;
namespace fs = std::filesystem;

template <int D>
int run(const std::string& caseDir, const Arguments& args, const PhysicalProperties& phys, const GenerateSettings& g) {
    std::ostringstream rows;
    const auto energyAt = [&](const std::string& name) {
        return mechanicalEnergy<D>(readCaseParticles<D>(caseDir, name, phys), phys, g);
    };
    const auto first = selectTimes(caseDir, "").front();
    const double e0 = energyAt(first.first).total;
    const auto times = selectTimes(caseDir, args.get("-time"));
    for (const auto& [name, t] : times) {
        const MechanicalEnergy e = energyAt(name);
        const double rate = dissipationRatePercent(e, e0);
        rows << energyCsvRow(t, e, e0);
        std::printf("  t = %-10s E_k %.6g, E_p %.6g, E_M %.6g, E_lowest %.6g, R_ED %+.3f %%\n", name.c_str(), e.kinetic,
                    e.potential, e.total, e.lowest, rate);
    }
    const std::string file = writePostProcessingCsv(caseDir, "energy", energyCsvHeader(), rows.str());
    std::printf("  wrote %s (%zu times%s; E_0 from time %s)\n", file.c_str(), times.size(),
                D == 2 ? ", energies per unit depth" : "", first.first.c_str());
    const MechanicalEnergy start = energyAt(first.first);
    if (std::isnan(dissipationRatePercent(start, e0)))
        std::printf("  note: E_0 is within %g of E_lowest (the phases start separated and at rest): R_ED is not defined\n",
                    dissipationRateMinimumShare);
    return 0;
}

int main(int argc, char** argv) {
    return runApplication("mmpsEnergy", [&] {
        Arguments args(argc, argv, {"-case", "-time"}, {}, "[-case DIR] [-time latestTime|t1,t2|a:b]");
        const std::string caseDir = args.caseDir();
        printHeader("mmpsEnergy", caseDir);
        const int dim = readDimension(caseDir);
        const PhysicalProperties phys = readPhysicalProperties(caseDir, dim);
        const GenerateSettings gen = readGenerateDict(caseDir, &phys);
        return dim == 2 ? run<2>(caseDir, args, phys, gen) : run<3>(caseDir, args, phys, gen);
    });
}
