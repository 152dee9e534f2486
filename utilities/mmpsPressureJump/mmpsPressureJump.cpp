// mmpsPressureJump: the pressure jump across every bubble or droplet of the dispersed phase, against Laplace's
// law with its measured radius (lib/postProcessing/FieldAnalysis.hpp gives the definitions).
// Writes postProcessing/pressureJump.csv: time,p_inside,p_outside,jump,theory,bubble,radius,inside,outside.
#include "caseIO/CaseSettings.hpp"
#include "core/Application.hpp"
#include "core/Error.hpp"
#include "output/CsvFile.hpp"
#include "output/ParticleIO.hpp"
#include "preprocessing/ParticleGenerator.hpp"
#include "postProcessing/FieldAnalysis.hpp"
#include "postProcessing/FunctionObjects.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

using namespace mmps;
namespace fs = std::filesystem;

template <int D>
int run(const std::string& caseDir, const Arguments& args, const PhysicalProperties& phys, double l0) {
    BubbleSettings s;
    s.phase = dispersedPhase(phys, args.get("-phase"), "option -phase");
    // Laplace's law needs an interface with surface tension: one phase, or no sigma for this one, has no jump to test.
    if (phys.phases.size() < 2)
        throw InputError("constant/physicalProperties", "phases", 0,
                         "the case has one phase; the pressure jump is measured across the interface of two");
    bool sigma = false;
    for (const SurfaceTensionPair& st : phys.surfaceTension)
        sigma = sigma || ((st.phaseA == s.phase || st.phaseB == s.phase) && st.sigma > 0);
    if (!sigma)
        throw InputError("constant/physicalProperties", "surfaceTension", 0,
                         "no surface tension between phase " + phys.phases[s.phase].name +
                             " and another: Laplace's law gives no jump to compare with");
    s.linkDistance = args.number("-linkDistance", s.linkDistance);
    const double band = args.number("-band", 4.0);
    std::printf("  phase    %s, band %g l0 (pressures averaged farther than it from the interface and walls)\n",
                phys.phases[s.phase].name.c_str(), band);
    std::ostringstream rows;
    BubbleTracker<D> tracker;
    const auto times = selectTimes(caseDir, args.get("-time"));
    for (const auto& [name, t] : times) {
        const ParticleSet<D> ps = readCaseParticles<D>(caseDir, name, phys);
        auto bubbles = findBubbles<D>(ps, l0, upwardDirection<D>(phys), s);
        tracker.assign(bubbles);
        const std::vector<PressureJump> jumps = pressureJumps<D>(ps, bubbles, phys, s.phase, l0, band);
        rows << pressureJumpCsvRows(t, jumps);
        int unmeasured = 0;
        double largestUnmeasured = 0;
        for (const PressureJump& j : jumps) {
            if (j.inside == 0) {
                // A fragment, or a droplet too coarse (R/l0 below about band + 1): counted in one line per time
                // below instead of printing NaN (a broken-up drop has hundreds of one-particle fragments).
                ++unmeasured, largestUnmeasured = std::max(largestUnmeasured, j.radius);
                continue;
            }
            std::printf("  t = %-10s bubble %d: R = %.5g, jump %.6g against Laplace %.6g (%+.2f %%)\n", name.c_str(), j.bubble,
                        j.radius, j.jump, j.theory, j.theory != 0 ? 100 * (j.jump / j.theory - 1) : 0.0);
        }
        if (unmeasured > 0)
            std::printf("  t = %-10s %d bubble(s) up to R = %.5g (%.3g l0) with no particle farther than %g l0 from the "
                        "interface: no inside pressure (a smaller -band measures it)\n",
                        name.c_str(), unmeasured, largestUnmeasured, largestUnmeasured / l0, band);
    }
    const std::string file = writePostProcessingCsv(caseDir, "pressureJump", pressureJumpCsvHeader(), rows.str());
    std::printf("  wrote %s (%zu times)\n", file.c_str(), times.size());
    return 0;
}

int main(int argc, char** argv) {
    return runApplication("mmpsPressureJump", [&] {
        const std::string usage = "[-case DIR] [-time latestTime|t1,t2|a:b] [-phase NAME] [-band B/l0 (4)] [-linkDistance L/l0 (1.5)]";
        Arguments args(argc, argv, {"-case", "-time", "-phase", "-band", "-linkDistance"}, {}, usage);
        const std::string caseDir = args.caseDir();
        printHeader("mmpsPressureJump", caseDir);
        const int dim = readDimension(caseDir);
        const PhysicalProperties phys = readPhysicalProperties(caseDir, dim);
        const GenerateSettings gen = readGenerateDict(caseDir, &phys);
        return dim == 2 ? run<2>(caseDir, args, phys, gen.spacing) : run<3>(caseDir, args, phys, gen.spacing);
    });
}
