// mmpsBubbles: finds the bubbles of the dispersed phase at each written time and measures them.
// Writes postProcessing/bubbles.csv (time,bubble,volume,x,y,z,u,v,w,ymin,ymax,circularity,surface,particles and the
// contour's bounding box box_xmin ... box_zmax)
// and the interface of every bubble as postProcessing/bubbles/<time>/interface.vtp.
#include "caseIO/CaseSettings.hpp"
#include "core/Application.hpp"
#include "core/Error.hpp"
#include "output/CsvFile.hpp"
#include "output/ParticleIO.hpp"
#include "preprocessing/ParticleGenerator.hpp"
#include "postProcessing/FunctionObjects.hpp"


#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

using namespace mmps;
namespace fs = std::filesystem;

namespace {

template <int D>
int run(const std::string& caseDir, const Arguments& args, const PhysicalProperties& phys, double l0) {
    BubbleSettings s;
    s.phase = dispersedPhase(phys, args.get("-phase"), "option -phase");
    s.linkDistance = args.number("-linkDistance", s.linkDistance);
    s.smoothingRadius = args.number("-smoothingRadius", s.smoothingRadius);
    const Vec<D> up = upwardDirection<D>(phys);
    std::printf("  phase    %s (index %d), link distance %g l0, phase-field radius %g l0, l0 = %g\n",
                phys.phases[s.phase].name.c_str(), s.phase, s.linkDistance, s.smoothingRadius, l0);
    const auto times = selectTimes(caseDir, args.get("-time"));
    const fs::path pp = fs::path(caseDir) / "postProcessing";
    // the default (lightest) phase's results are bubbles.csv and bubbles/; another phase's are named for it, so that
    // -phase liquid does not overwrite the gas's contours
    const std::string base = s.phase == dispersedPhase(phys, "", "") ? "bubbles" : "bubbles_" + phys.phases[s.phase].name;
    std::ostringstream rows;
    BubbleTracker<D> tracker;
    for (const auto& [name, t] : times) {
        const ParticleSet<D> ps = readCaseParticles<D>(caseDir, name, phys);
        auto bubbles = findBubbles<D>(ps, l0, up, s);
        tracker.assign(bubbles);
        rows << bubblesCsvRows<D>(t, bubbles);
        writeInterfaces<D>((pp / base / name / "interface.vtp").string(), bubbles);
        if (bubbles.empty()) std::printf("  t = %-10s no bubble\n", name.c_str());
        else
            std::printf("  t = %-10s %zu bubble%s; bubble %d: volume %.6g, centroid height %.6g, %s %.4f\n",
                        name.c_str(), bubbles.size(), bubbles.size() > 1 ? "s" : "", bubbles[0].label, bubbles[0].volume,
                        dot(bubbles[0].centroid, up), D == 2 ? "circularity" : "sphericity", bubbles[0].circularity);
    }
    const std::string csvName = writePostProcessingCsv(caseDir, base, bubblesCsvHeader(), rows.str());
    std::printf("  wrote %s (%zu times) and postProcessing/%s/<time>/interface.vtp (series %s/interface.pvd)\n",
                csvName.c_str(), times.size(), base.c_str(), base.c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    return runApplication("mmpsBubbles", [&] {
        const std::string usage = "[-case DIR] [-time latestTime|t1,t2|a:b] [-phase NAME] [-linkDistance L/l0] [-smoothingRadius R/l0]";
        Arguments args(argc, argv, {"-case", "-time", "-phase", "-linkDistance", "-smoothingRadius"}, {}, usage);
        const std::string caseDir = args.caseDir();
        printHeader("mmpsBubbles", caseDir);
        const int dim = readDimension(caseDir);
        const PhysicalProperties phys = readPhysicalProperties(caseDir, dim);
        const GenerateSettings gen = readGenerateDict(caseDir, &phys);
        return dim == 2 ? run<2>(caseDir, args, phys, gen.spacing) : run<3>(caseDir, args, phys, gen.spacing);
    });
}
