// mmpsDensityProfile: the horizontally averaged density against height (the paper's Fig. 26), with the fully
// separated profile beside it (lib/postProcessing/FieldAnalysis.hpp).
// Writes postProcessing/densityProfile.csv: time,height,density,separated,particles (height above the domain's
// lower side along -g; slabs of -bin metres, default l0).
#include "caseIO/CaseSettings.hpp"
#include "core/Application.hpp"
#include "output/CsvFile.hpp"
#include "output/ParticleIO.hpp"
#include "preprocessing/ParticleGenerator.hpp"
#include "postProcessing/FieldAnalysis.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

using namespace mmps;
namespace fs = std::filesystem;

template <int D>
int run(const std::string& caseDir, const Arguments& args, const PhysicalProperties& phys, const GenerateSettings& g) {
    const double bin = args.number("-bin", g.spacing);
    std::ostringstream rows;
    rows.precision(10);
    const auto times = selectTimes(caseDir, args.get("-time"));
    for (const auto& [name, t] : times) {
        const ParticleSet<D> ps = readCaseParticles<D>(caseDir, name, phys);
        const DensityProfile p = densityProfile<D>(ps, phys, g, bin);
        for (std::size_t b = 0; b < p.height.size(); ++b)
            rows << t << ',' << p.height[b] << ',' << p.density[b] << ',' << p.separated[b] << ',' << p.particles[b] << '\n';
    }
    const std::string file = writePostProcessingCsv(caseDir, "densityProfile", "time,height,density,separated,particles", rows.str());
    std::printf("  slabs of %g m, %zu times: wrote %s\n", bin, times.size(), file.c_str());
    return 0;
}

int main(int argc, char** argv) {
    return runApplication("mmpsDensityProfile", [&] {
        Arguments args(argc, argv, {"-case", "-time", "-bin"}, {}, "[-case DIR] [-time latestTime|t1,t2|a:b] [-bin metres (l0)]");
        const std::string caseDir = args.caseDir();
        printHeader("mmpsDensityProfile", caseDir);
        const int dim = readDimension(caseDir);
        const PhysicalProperties phys = readPhysicalProperties(caseDir, dim);
        const GenerateSettings gen = readGenerateDict(caseDir, &phys);
        return dim == 2 ? run<2>(caseDir, args, phys, gen) : run<3>(caseDir, args, phys, gen);
    });
}
