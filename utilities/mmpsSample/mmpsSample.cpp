// mmpsSample: field values along a line or at points, interpolated from the fluid particles with the MPS kernel
// (OpenFOAM's sample). Fields: pressure, u, v(, w), density, alpha.<phase>; NaN where no fluid is within re.
// Writes postProcessing/<name>.csv: time,distance,x,y(,z),<fields> (distance along the line, or the point index).
#include "caseIO/CaseSettings.hpp"
#include "core/Application.hpp"
#include "core/Error.hpp"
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
int run(const std::string& caseDir, const Arguments& args, const PhysicalProperties& phys, const CaseSettings& s) {
    const double l0 = s.generate.spacing;
    std::vector<Vec<D>> points;
    std::vector<double> distance;
    auto vec = [&](const std::vector<double>& c, std::size_t at, const std::string& flag) {
        if (c.size() < at + D) throw InputError("option " + flag + ": expected " + std::to_string(D) + " coordinates per point");
        Vec<D> x;
        for (int k = 0; k < D; ++k) x[k] = c[at + k];
        return x;
    };
    if (args.has("-line")) {
        const std::vector<double> c = args.numbers("-line");
        if (c.size() != 2 * D)
            throw InputError("option -line: expected the two end points, " + std::to_string(2 * D) + " numbers (x0,y0" +
                             (D == 3 ? ",z0" : "") + "," + "x1,y1" + (D == 3 ? ",z1" : "") + ")");
        const Vec<D> a = vec(c, 0, "-line"), b = vec(c, D, "-line");
        const double length = std::sqrt(norm2(b - a));
        const int n = args.has("-points") ? int(args.number("-points", 0)) : std::max(2, int(std::ceil(length / (0.5 * l0))) + 1);
        if (n < 2) throw InputError("option -points: expected at least 2 points along the line");
        for (int i = 0; i < n; ++i) {
            const double f = double(i) / (n - 1);
            points.push_back(a + (b - a) * f), distance.push_back(f * length);
        }
    } else if (args.has("-at")) {
        const std::vector<double> c = args.numbers("-at");
        if (c.empty() || c.size() % D) throw InputError("option -at: expected points of " + std::to_string(D) + " coordinates");
        for (std::size_t i = 0; i < c.size(); i += D) points.push_back(vec(c, i, "-at")), distance.push_back(double(i / D));
    } else {
        throw InputError("mmpsSample needs -line x0,y0,x1,y1 (with -points N) or -at x,y;x,y");
    }
    // Points outside the domain box sample nothing: all of them is a mistake in the option, not a result.
    std::size_t outsideBox = 0;
    for (const Vec<D>& x : points) {
        bool in = true;
        for (int k = 0; k < D; ++k) in = in && x[k] >= s.generate.domainMin[k] && x[k] <= s.generate.domainMax[k];
        outsideBox += !in;
    }
    if (outsideBox == points.size()) {
        std::string box;
        for (int k = 0; k < D; ++k) {
            char buf[80];
            std::snprintf(buf, sizeof buf, "%s[%g, %g]", k ? " x " : "", s.generate.domainMin[k], s.generate.domainMax[k]);
            box += buf;
        }
        throw InputError(std::string("option ") + (args.has("-line") ? "-line" : "-at") +
                         ": every point lies outside the domain " + box + " of system/generateDict");
    }
    const double re = args.number("-radius", s.schemes.reGradient) * l0;
    const std::string name = args.get("-name", "sample");
    std::ostringstream rows;
    // -line: the distance along it; -at: the point's index in the list
    const std::string header = sampleCsvHeader<D>(phys, args.has("-line"));
    const auto times = selectTimes(caseDir, args.get("-time"));
    // Points that no fluid particle reaches (outside the fluid or the domain) sample NaN: say which, at the first
    // time it happens, and at how many times (a free surface moves past a probe).
    int nanTimes = 0;
    for (const auto& [dir, t] : times) {
        const ParticleSet<D> ps = readCaseParticles<D>(caseDir, dir, phys);
        const SampledFields<D> f = sampleFields<D>(ps, phys, points, re);
        int outside = 0;
        std::string which;
        for (std::size_t p = 0; p < points.size(); ++p)
            if (!f.values[p].empty() && std::isnan(f.values[p][0]) && ++outside <= 5)
                which += (which.empty() ? "" : ", ") + std::to_string(p);
        if (outside > 0 && nanTimes++ == 0)
            std::printf("--> warning: %d of %zu points (%s%s) have no fluid particle within %g l0 at t = %s: their "
                        "fields are NaN (outside the fluid or the domain)\n", outside, points.size(), which.c_str(),
                        outside > 5 ? ", ..." : "", re / l0, dir.c_str());
        rows << sampleCsvRows<D>(t, distance, points, f);
    }
    if (nanTimes > 1)
        std::printf("--> warning: points sample NaN at %d of the %zu times\n", nanTimes, times.size());
    const std::string file = writePostProcessingCsv(caseDir, name, header, rows.str());
    std::printf("  %zu points, kernel radius %g l0, %zu times: wrote %s\n", points.size(), re / l0, times.size(), file.c_str());
    return 0;
}

int main(int argc, char** argv) {
    return runApplication("mmpsSample", [&] {
        const std::string usage = "[-case DIR] [-time ...] (-line x0,y0,x1,y1 [-points N] | -at x,y;x,y) [-name sample] "
                                  "[-radius re/l0 (reGradient)]";
        Arguments args(argc, argv, {"-case", "-time", "-line", "-points", "-at", "-name", "-radius"}, {}, usage);
        const std::string caseDir = args.caseDir();
        printHeader("mmpsSample", caseDir);
        CaseSettings s;
        s.caseDir = caseDir;
        const int dim = readDimension(caseDir);
        s.physics = readPhysicalProperties(caseDir, dim);
        s.generate = readGenerateDict(caseDir, &s.physics);
        s.schemes = readSchemes(caseDir);
        return dim == 2 ? run<2>(caseDir, args, s.physics, s) : run<3>(caseDir, args, s.physics, s);
    });
}
