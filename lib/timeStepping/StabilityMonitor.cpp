#include "timeStepping/StabilityMonitor.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "output/CsvFile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace mmps {

namespace {
constexpr double volumeWarning = 0.05;  // a phase volume change worth a warning (the issue asks for 2 % in its checks)
}
namespace fs = std::filesystem;

StabilityMonitor::StabilityMonitor(const std::string& caseDir, const std::vector<std::string>& phaseNames,
                                   double speedBound, double startTime, long startStep)
    : phases_(phaseNames), speedBound_(speedBound), startTime_(startTime), restart_(startStep > 0) {
    const fs::path file = fs::path(caseDir) / "postProcessing" / "stability.csv";
    file_ = file.string();
    fs::create_directories(file.parent_path());
    std::string kept;
    if (startTime > 0 && fs::exists(file)) {
        std::ifstream in(file);
        std::string line;
        std::getline(in, line);
        // The rows up to the start's step, by the step column: a time printed with 8 digits may round above the
        // start time (0.45342976969 as 0.45342977), and the stop step's row would be lost.
        long dropped = 0;
        while (std::getline(in, line)) {
            const std::size_t comma = line.find(',');
            if (comma != std::string::npos && std::strtol(line.c_str() + comma + 1, nullptr, 10) <= startStep) kept += line + '\n';
            else dropped += !line.empty();
        }
        in.close();
        keepSupersededRows(file_, dropped);
    }
    out_.open(file, std::ios::trunc);
    out_ << "time,step,dt,ppe_iterations,ppe_residual,ppe_converged,max_speed,speed_bound,min_distance_l0,stranded";
    for (const auto& p : phases_) out_ << ",volume_" << p << ",volume_change_" << p;
    out_ << '\n' << kept;
    out_.precision(8);
    if (!out_) throw SolverError("cannot write " + file_);
}

void StabilityMonitor::record(const StabilityRecord& r) {
    if (initialVolume_.empty()) initialVolume_ = r.phaseVolume, worstVolumeChange_.assign(r.phaseVolume.size(), 0.0);
    out_ << r.time << ',' << r.step << ',' << r.dt << ',' << r.ppeIterations << ',' << r.ppeResidual << ','
         << int(r.ppeConverged) << ',' << r.maxSpeed << ',' << speedBound_ << ',' << r.minDistance << ',' << r.stranded;
    for (std::size_t k = 0; k < r.phaseVolume.size(); ++k) {
        const double change = initialVolume_[k] > 0 ? r.phaseVolume[k] / initialVolume_[k] - 1 : 0.0;
        out_ << ',' << r.phaseVolume[k] << ',' << change;
        if (std::abs(change) > std::abs(worstVolumeChange_[k])) worstVolumeChange_[k] = change;
        if (std::abs(change) > volumeWarning && !warnedVolume_) {
            char buf[200];
            std::snprintf(buf, sizeof buf, "t = %g: the volume of phase %s has changed by %+.1f %% (more than %.0f %%): "
                          "particles crowd or open up; see postProcessing/stability.csv", r.time, phases_[k].c_str(),
                          100 * change, 100 * volumeWarning);
            log::warning(buf);
            warnedVolume_ = true;
        }
    }
    out_ << '\n';
    // Every row flushed: a second Ctrl-C ends the process without closing the file, and a restart appends after the
    // last written time, so rows left in the buffer would be a gap (one write a step costs nothing beside the step).
    ++records_;
    out_.flush();
    if (!out_) throw SolverError("cannot write " + file_);
    ppeFailures_ += !r.ppeConverged;
    largestDt_ = std::max(largestDt_, r.dt);
    if (r.maxSpeed > maxSpeed_) maxSpeed_ = r.maxSpeed, maxSpeedTime_ = r.time;
    speeds_.push_back(float(r.maxSpeed));
    minDistance_ = std::min(minDistance_, r.minDistance);
    maxStranded_ = std::max(maxStranded_, r.stranded);
    lastWithinBound_ = !(speedBound_ > 0 && r.maxSpeed > speedBound_);
    if (speedBound_ > 0 && r.maxSpeed > speedBound_) {
        ++overSpeed_;
        if (r.maxSpeedPhase >= 0 && r.maxSpeedPhase < int(phases_.size())) {
            overSpeedByPhase_.resize(phases_.size(), 0);
            ++overSpeedByPhase_[std::size_t(r.maxSpeedPhase)];
        }
        // a note, not a warning: an impact's jets exceed it and fall back; the closing lines say which it was
        if (!warnedSpeed_)
            log::info("  note: t = " + std::to_string(r.time) + ": largest speed " + std::to_string(r.maxSpeed) +
                      " m/s" +
                      (r.maxSpeedPhase >= 0 && r.maxSpeedPhase < int(phases_.size())
                           ? ", a particle of phase " + phases_[std::size_t(r.maxSpeedPhase)] + ","
                           : std::string()) +
                      " exceeds the physical bound " + std::to_string(speedBound_) +
                      " m/s (free fall over the domain, or the capillary pressure); the run's closing lines say whether "
                      "it fell back or kept rising (postProcessing/stability.csv)");
        warnedSpeed_ = true;
    }
}

std::vector<std::string> StabilityMonitor::warnings(const std::string& advice, const std::string& compactionAdvice,
                                                   bool stopped) const {
    std::vector<std::string> out;
    char buf[400];
    for (std::size_t k = 0; k < worstVolumeChange_.size(); ++k)
        if (std::abs(worstVolumeChange_[k]) > volumeWarning) {
            std::snprintf(buf, sizeof buf, " changed by up to %+.1f %% in this run: the particles crowded or opened up, "
                          "and the result is not to be trusted; ", 100 * worstVolumeChange_[k]);
            out.emplace_back("the volume of phase " + phases_[k] + buf +
                             (worstVolumeChange_[k] < 0 ? compactionAdvice : std::string()) + advice);
        }
    // A PPE that stops at maxIter leaves the velocity short of divergence-free; in a few steps it is made up, in
    // many the run is not the scheme's. (Each unconverged step is also counted in the summary.)
    if (ppeFailures_ > std::max(10L, records_ / 100)) {
        std::snprintf(buf, sizeof buf, "the PPE did not converge in %ld of %ld steps: the pressure, and so the run, is "
                      "not to be trusted; ", ppeFailures_, records_);
        out.emplace_back(std::string(buf) + "raise maxIter (or loosen tolerance) in system/mpsSolution, or try solver: "
                         "CHOLMOD there (the CPU backend)");
    }
    if (!stopped && overSpeedOften() && speedStillHigh())
        out.emplace_back(overSpeedText() + ") and was as high over the last fifth of the run: the flow may be diverging "
                         "slowly; " + advice);
    return out;
}

bool StabilityMonitor::overSpeedOften() const { return overSpeed_ > std::max(10L, records_ / 100); }

std::string StabilityMonitor::overSpeedText() const {
    char buf[200];
    std::snprintf(buf, sizeof buf, "the largest speed exceeded the physical bound %.4g m/s in %ld of %ld steps (up to "
                  "%.4g m/s", speedBound_, overSpeed_, records_, maxSpeed_);
    return buf + overSpeedPhases();
}

bool StabilityMonitor::speedStillHigh() const {
    const std::size_t n = speeds_.size();
    if (n < 5) return true;
    const auto tail = speeds_.begin() + std::ptrdiff_t(n - n / 5);  // the last fifth of the records
    const float before = *std::max_element(speeds_.begin(), tail), after = *std::max_element(tail, speeds_.end());
    return after > speedBound_ && after >= before;
}

std::vector<std::string> StabilityMonitor::notes(bool stopped) const {
    std::vector<std::string> out;
    if (stopped && overSpeedOften() && speedStillHigh())
        out.emplace_back(overSpeedText() + ") and was still as high when the run was stopped: continue it to see whether "
                         "the speed falls back (an impact's jets) or keeps rising (postProcessing/stability.csv)");
    if (overSpeedOften() && !speedStillHigh()) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "the largest speed exceeded the free-fall bound %.4g m/s in %ld of %ld steps",
                      speedBound_, overSpeed_, records_);
        std::string text = std::string(buf) + overSpeedPhases();
        std::snprintf(buf, sizeof buf, "; it rose to %.4g m/s at t = %.4g and fell back", maxSpeed_, maxSpeedTime_);
        out.emplace_back(text + buf + ": as the jets of an impact do (a dam break's run-up at the far wall), or a light "
                         "phase squeezed out where a heavy one closes on it (air trapped under the run-up); where the "
                         "flow has no impact or splash, look at postProcessing/stability.csv");
    }
    return out;
}

std::string StabilityMonitor::overSpeedPhases() const {
    std::string out;
    for (std::size_t k = 0; k < overSpeedByPhase_.size(); ++k)
        if (overSpeedByPhase_[k] > 0)
            out += (out.empty() ? "; the fastest particle of phase " : ", ") + phases_[k] + " in " +
                   std::to_string(overSpeedByPhase_[k]) + (out.empty() ? " of them" : "");
    return out;
}

std::vector<std::string> StabilityMonitor::summary() const {
    std::vector<std::string> lines;
    char buf[256];
    // a restart's summary is of its own steps (stability.csv holds the steps before it too)
    char from[64] = "";
    if (restart_) std::snprintf(from, sizeof from, " of this run (from t = %.6g)", startTime_);
    std::snprintf(buf, sizeof buf, "  stability: %ld steps%s, PPE not converged in %ld; largest speed %.4g m/s (bound %.4g, exceeded in %ld steps)",
                  records_, from, ppeFailures_, maxSpeed_, speedBound_, overSpeed_);
    lines.emplace_back(buf);
    if (records_ > 0)
        std::snprintf(buf, sizeof buf, "             smallest particle distance %.3g l0; at most %d stranded particles in one step",
                      minDistance_, maxStranded_);
    else  // a run that failed in its first step
        std::snprintf(buf, sizeof buf, "             no step completed");
    lines.emplace_back(buf);
    std::string v = "             largest volume change:";
    for (std::size_t k = 0; k < worstVolumeChange_.size(); ++k) {
        std::snprintf(buf, sizeof buf, " %s %+.2f%%", phases_[k].c_str(), 100 * worstVolumeChange_[k]);
        v += buf;
    }
    lines.push_back(v + " (postProcessing/stability.csv)");
    return lines;
}

} // namespace mmps
