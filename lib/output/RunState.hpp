// The solver state that a time directory needs beyond its particles, so that a restart continues the run
// bit for bit (OpenFOAM keeps the same in <time>/uniform/): T/uniform/time, YAML.
// It is written before T/particles.vtu, whose atomic rename completes the directory.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace mmps {

// A bubble tracker's memory: the labels and particle ids of the bubbles it saw last.
struct TrackerState {
    int nextLabel = 0;
    std::vector<int> labels;
    std::vector<std::vector<std::int64_t>> ids;
};

struct FunctionState {
    std::string name;
    double nextTime = 0;  // the function object's next evaluation
    TrackerState tracker;
    double reference = 0; // energy: E_0 of Eq. (27), the mechanical energy at the run's first time
    bool haveReference = false; // ... once the function has been evaluated
};

struct RunState {
    double time = 0;
    long step = 0;                          // steps since the run's first time (sets the particle reordering)
    double pressureScale = 0;               // dP of the sound-speed rule and the speed bound, fixed at the first start
    std::vector<double> initialPhaseVolume; // the stability monitor's reference volumes
    // The write time the run was heading for and the writeInterval it was counted with: the steps land on it, so a
    // restart that recomputed it from the time would round it otherwise and part from the uninterrupted run.
    double nextWrite = 0, writeInterval = 0; // 0: not recorded (a run state from before 2026-12-21)
    std::vector<FunctionState> functions;
    const FunctionState* function(const std::string& name) const;
};

// Writes dir/uniform/time (temporary name, then rename); a failure is a SolverError.
void writeRunState(const std::string& timeDir, const RunState& state);
// Reads dir/uniform/time; false when the directory has none (the start from mmpsGenerate, or an older run).
// A malformed file is an InputError naming it.
bool readRunState(const std::string& timeDir, RunState& state);

} // namespace mmps
