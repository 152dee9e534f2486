// What the solver watches every step on stiff cases, written to postProcessing/stability.csv and summarised in
// the log: PPE convergence, the largest speed against a physical bound, the smallest particle distance, each
// phase's volume, and dispersed particles stranded alone inside another phase (penetration).
// NaN/Inf and particles leaving the domain end the run (SemiImplicitSolver::checkState, buildGrid), with the
// failing state written beside the last good time.
#pragma once
#include <fstream>
#include <string>
#include <vector>

namespace mmps {

struct StabilityRecord {
    double time = 0, dt = 0;
    long step = 0;
    int ppeIterations = 0;
    double ppeResidual = 0;
    bool ppeConverged = true;
    double maxSpeed = 0;
    int maxSpeedPhase = -1;          // the fastest particle's phase, where maxSpeed exceeds the bound (-1: not sought)
    double minDistance = 0;          // / l0, between any fluid particle and any other particle
    int stranded = 0;                // fluid particles with no same-phase neighbour but other-phase ones
    std::vector<double> phaseVolume; // sum over the phase of l0^D n0 / n_i
};

class StabilityMonitor {
public:
    // Opens postProcessing/stability.csv (a restart at startTime > 0 keeps the rows of the steps up to startStep: they
    // are the steps before it).
    StabilityMonitor(const std::string& caseDir, const std::vector<std::string>& phaseNames, double speedBound,
                     double startTime, long startStep);
    void record(const StabilityRecord& r);
    // Log lines: PPE failures, worst speed ratio, smallest distance, largest volume change per phase, stranded.
    std::vector<std::string> summary() const;
    // Closing warnings where the record says the result is not to be trusted: a phase's volume changed by more
    // than 5 %, or the speed over its bound in more than 1 % of the steps (and 10). `advice` names what to change.
    // The speed is over its bound in that share of steps and, over the last fifth of the run, as high as before
    // (the flow gathers speed to the end: slow divergence). Where it exceeded the bound and fell back (an impact's
    // jets, a splash), `notes` says so instead.
    // A phase that lost volume (compaction) gets `compactionAdvice` before `advice`.
    // A run stopped by a signal or stopAt (`stopped`) may end amid an impact: a speed still over the bound is then a
    // note, not the slow divergence's warning.
    std::vector<std::string> warnings(const std::string& advice, const std::string& compactionAdvice = "",
                                      bool stopped = false) const;
    double largestStep() const { return largestDt_; }  // the largest dt recorded in this run
    std::vector<std::string> notes(bool stopped = false) const;
    // The last record's largest speed was within the physical bound (or there is no bound).
    bool withinBound() const { return lastWithinBound_; }
    double speedBound() const { return speedBound_; }
    // The reference volumes of volume_change (the first record's); a restart hands them on.
    const std::vector<double>& initialVolumes() const { return initialVolume_; }
    void setInitialVolumes(const std::vector<double>& v) {
        if (!v.empty()) initialVolume_ = v, worstVolumeChange_.assign(v.size(), 0.0);
    }

private:
    std::string file_;
    std::ofstream out_;
    std::vector<std::string> phases_;
    double speedBound_;
    double startTime_;
    bool restart_;  // the summary says its steps are this run's
    std::vector<double> initialVolume_, worstVolumeChange_;
    long records_ = 0, ppeFailures_ = 0, overSpeed_ = 0;
    std::vector<long> overSpeedByPhase_;  // the over-bound steps by the fastest particle's phase
    std::string overSpeedPhases() const;  // "; the fastest particle of phase air in 700 of them, water in 56"
    double maxSpeed_ = 0, minDistance_ = 1e300, maxSpeedTime_ = 0, largestDt_ = 0;
    std::vector<float> speeds_;  // the largest speed of every record of this run (growing or falling back)
    bool speedStillHigh() const;  // over the bound in the last fifth of the records, and as high as before it
    bool overSpeedOften() const;  // over the bound in more than 1 % of the steps (and 10)
    std::string overSpeedText() const;  // "the largest speed exceeded ... (up to X m/s; the fastest particle of ..." 
    int maxStranded_ = 0;
    bool warnedSpeed_ = false, warnedVolume_ = false, lastWithinBound_ = true;
};

} // namespace mmps
