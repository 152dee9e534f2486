#include "postProcessing/FunctionObjects.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "output/CsvFile.hpp"
#include "output/ParticleIO.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mmps {
namespace fs = std::filesystem;

const char* bubblesCsvHeader() {
    return "time,bubble,volume,x,y,z,u,v,w,ymin,ymax,circularity,surface,particles,"
           "box_xmin,box_xmax,box_ymin,box_ymax,box_zmin,box_zmax";
}

template <int D>
std::string bubblesCsvRows(double t, const std::vector<Bubble<D>>& bubbles) {
    std::ostringstream out;
    out.precision(10);
    for (const auto& b : bubbles) {
        out << t << ',' << b.label << ',' << b.volume;
        for (int k = 0; k < 3; ++k) out << ',' << (k < D ? b.centroid[k] : 0.0);
        for (int k = 0; k < 3; ++k) out << ',' << (k < D ? b.velocity[k] : 0.0);
        out << ',' << b.lower << ',' << b.upper << ',' << b.circularity << ',' << b.surface << ',' << b.particles;
        for (int k = 0; k < 3; ++k) out << ',' << (k < D ? b.boxMin[k] : 0.0) << ',' << (k < D ? b.boxMax[k] : 0.0);
        out << '\n';
    }
    return out.str();
}

int dispersedPhase(const PhysicalProperties& phys, const std::string& name, const std::string& where) {
    if (!name.empty()) {
        const int k = phys.phaseIndex(name);
        if (k >= 0) return k;
        std::string known;
        for (const auto& p : phys.phases) known += (known.empty() ? "" : ", ") + p.name;
        throw InputError(where + ": constant/physicalProperties has no phase '" + name + "' (phases: " + known + ")");
    }
    int lightest = 0;
    for (std::size_t k = 1; k < phys.phases.size(); ++k)
        if (phys.phases[k].rho <= phys.phases[lightest].rho) lightest = int(k);  // ties: the later listed
    return lightest;
}

template <int D>
Vec<D> upwardDirection(const PhysicalProperties& phys) {
    Vec<D> up = Vec<D>::zero();
    double g = 0;
    for (int k = 0; k < D; ++k) g += phys.gravity[k] * phys.gravity[k];
    g = std::sqrt(g);
    if (g > 0)
        for (int k = 0; k < D; ++k) up[k] = -phys.gravity[k] / g;
    else
        up[1] = 1.0;
    return up;
}

template <int D>
InRunFunction<D>::InRunFunction(const FunctionObject& f, const CaseSettings& s, double startTime,
                                const FunctionState* restart)
    : f_(f), caseDir_(s.caseDir), physics_(s.physics), generate_(s.generate), l0_(s.generate.spacing),
      up_(upwardDirection<D>(s.physics)) {
    if (f.type == "bubbles" || f.type == "pressureJump")
        settings_.phase = dispersedPhase(s.physics, f.phase, "system/controlDict: functions." + f.name + ".phase");
    if (f.type == "probes") {
        probeRadius_ = (f.radius > 0 ? f.radius : s.schemes.reGradient) * l0_;
        for (std::size_t k = 0; k < f.points.size(); ++k) {
            Vec<D> x;
            for (int m = 0; m < D; ++m) x[m] = f.points[k][m];
            probes_.push_back(x), probeIndex_.push_back(double(k));
        }
    }
    settings_.linkDistance = f.linkDistance;
    settings_.smoothingRadius = f.smoothingRadius;
    next_ = restart ? restart->nextTime : startTime;
    if (restart) tracker_.restore(restart->tracker), energyReference_ = restart->reference, haveReference_ = restart->haveReference;
    const std::string header = f.type == "energy"         ? std::string(energyCsvHeader())
                               : f.type == "pressureJump" ? std::string(pressureJumpCsvHeader())
                               : f.type == "probes"       ? sampleCsvHeader<D>(s.physics, false)
                                                          : std::string(bubblesCsvHeader());
    // A restart keeps the rows before its next evaluation and continues the file.
    const fs::path file = fs::path(caseDir_) / "postProcessing" / (f.name + ".csv");
    fs::create_directories(file.parent_path());
    std::string kept;
    const double keepBefore = next_ - 1e-9 * f_.interval;
    if (startTime > 0 && fs::exists(file)) {
        std::ifstream in(file);
        std::string oldHeader, line;
        std::getline(in, oldHeader);
        // A file of an earlier version with fewer columns (columns are only ever appended): its rows get empty
        // cells for the new ones, read as missing values; any other layout is kept aside whole, not mixed in.
        const std::string now(header);
        std::string pad;
        bool mixable = oldHeader == now;
        if (!mixable && now.compare(0, oldHeader.size() + 1, oldHeader + ",") == 0) {
            pad.assign(std::size_t(std::count(now.begin() + std::ptrdiff_t(oldHeader.size()), now.end(), ',')), ',');
            mixable = true;
        }
        if (mixable) {
            long dropped = 0;
            while (std::getline(in, line))
                if (std::strtod(line.c_str(), nullptr) < keepBefore) kept += line + pad + '\n';
                else dropped += !line.empty();
            in.close();
            keepSupersededRows(file.string(), dropped);
        } else {
            in.close();
            const fs::path aside = fs::path(file.string() + ".beforeRestart");
            std::error_code ec;
            fs::rename(file, aside, ec);
            log::warning("postProcessing/" + f.name + ".csv has other columns than this version writes; kept as " +
                         aside.filename().string() + ", and the restart's rows start a new file");
        }
    }
    std::ofstream out(file, std::ios::trunc);
    out << header << '\n' << kept;
    if (!out) throw SolverError("cannot write " + file.string());
}

template <int D>
void InRunFunction<D>::execute(const ParticleSet<D>& ps, double time, bool writeInterface) {
    const fs::path file = fs::path(caseDir_) / "postProcessing" / (f_.name + ".csv");
    std::ofstream out(file, std::ios::app);
    std::vector<Bubble<D>> bubbles;
    if (f_.type == "probes") {
        out << sampleCsvRows<D>(time, probeIndex_, probes_, sampleFields<D>(ps, physics_, probes_, probeRadius_));
    } else if (f_.type == "energy") {
        const MechanicalEnergy e = mechanicalEnergy<D>(ps, physics_, generate_);
        if (!haveReference_) energyReference_ = e.total, haveReference_ = true;
        out << energyCsvRow(time, e, energyReference_);
    } else {
        bubbles = findBubbles<D>(ps, l0_, up_, settings_);
        tracker_.assign(bubbles);
        if (f_.type == "pressureJump") {
            out << pressureJumpCsvRows(time, pressureJumps<D>(ps, bubbles, physics_, settings_.phase, l0_, f_.band));
        } else {
            out << bubblesCsvRows<D>(time, bubbles);
            last_ = Pieces{int(bubbles.size()), 0, 0, 0, time};  // for dispersalNote
            for (const auto& b : bubbles) {
                last_.particles += b.particles;
                if (b.particles <= 3) ++last_.tiny, last_.tinyParticles += b.particles;
            }
            if (!evaluated_) first_ = last_, evaluated_ = true;
        }
    }
    if (!out) throw SolverError("cannot write " + file.string());
    if (writeInterface && f_.type == "bubbles") {
        writeInterfaces<D>(interfaceFile(time), bubbles);
    }
    // The next evaluation: the first multiple of the interval after this time.
    next_ = (std::floor(time / f_.interval + 1e-6) + 1) * f_.interval;
}

template <int D>
void InRunFunction<D>::writeInterfaceAt(const ParticleSet<D>& ps, double time) const {
    if (f_.type != "bubbles") return;
    std::vector<Bubble<D>> bubbles = findBubbles<D>(ps, l0_, up_, settings_);
    BubbleTracker<D> tracker = tracker_;  // the ids the next evaluation would give, without moving the tracking on
    tracker.assign(bubbles);
    writeInterfaces<D>(interfaceFile(time), bubbles);
}

template <int D>
std::string InRunFunction<D>::dispersalNote() const {
    if (!evaluated_ || last_.particles == 0) return "";  // evaluated_: a bubbles function that has run
    const double share = double(last_.tinyParticles) / double(last_.particles);
    const double before = first_.particles > 0 ? double(first_.tinyParticles) / double(first_.particles) : 0.0;
    if (!(share > 0.05 && share > before)) return "";
    char buf[600];
    std::snprintf(buf, sizeof buf, "function %s: phase %s ended (t = %g) in %d pieces (%d at t = %g), %d of them of 1-3 "
                  "particles, too small for a contour, holding %.1f %% of its particles: the phase disperses below the "
                  "particle scale, which the stability record's particle volumes do not show (postProcessing/%s.csv); "
                  "a finer spacing resolves its films and drops with more particles",
                  f_.name.c_str(), physics_.phases[std::size_t(settings_.phase)].name.c_str(), last_.time, last_.all,
                  first_.all, first_.time, last_.tiny, 100 * share, f_.name.c_str());
    return buf;
}

template <int D>
std::string InRunFunction<D>::interfaceFile(double time) const {
    return (fs::path(caseDir_) / "postProcessing" / f_.name / timeName(time) / "interface.vtp").string();
}

template class InRunFunction<2>;
template class InRunFunction<3>;
template std::string bubblesCsvRows(double, const std::vector<Bubble<2>>&);
template std::string bubblesCsvRows(double, const std::vector<Bubble<3>>&);
template Vec<2> upwardDirection<2>(const PhysicalProperties&);
template Vec<3> upwardDirection<3>(const PhysicalProperties&);

} // namespace mmps
