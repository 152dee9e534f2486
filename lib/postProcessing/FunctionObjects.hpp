// In-run function objects (system/controlDict functions): the computations of the post-processing utilities,
// run during the solve at their own interval and written to the same files with the same columns.
#pragma once
#include "caseIO/CaseSettings.hpp"
#include "particles/ParticleSet.hpp"
#include "postProcessing/BubbleAnalysis.hpp"
#include "postProcessing/FieldAnalysis.hpp"

#include <memory>
#include <string>
#include <vector>

namespace mmps {

// One function object of controlDict: postProcessing/<name>.csv with the columns of its utility (bubbles:
// mmpsBubbles, and postProcessing/<name>/<time>/interface.vtp at the solver's write times; pressureJump:
// mmpsPressureJump; energy: mmpsEnergy, E_0 being the energy at the run's first time; probes: mmpsSample -at, the
// fields interpolated from the fluid particles at fixed points).
template <int D>
class InRunFunction {
public:
    // `restart`: its state saved with the start time directory; the CSV keeps the rows before the restored
    // next evaluation (before startTime without one), so a restart neither repeats nor loses rows.
    InRunFunction(const FunctionObject& f, const CaseSettings& s, double startTime, const FunctionState* restart = nullptr);
    double nextTime() const { return next_; }
    void execute(const ParticleSet<D>& ps, double time, bool writeInterface);
    // A bubbles function's interface.vtp for a time the solver writes off its interval (a stop by signal or
    // stopAt, an endTime between write times), leaving the CSV and the bubble ids' tracking as they are.
    void writeInterfaceAt(const ParticleSet<D>& ps, double time) const;
    // What a restart needs to continue the same rows and bubble ids.
    FunctionState state() const { return {f_.name, next_, tracker_.state(), energyReference_, haveReference_}; }
    // For the run's closing lines: a bubbles function whose phase ended with more than 5 % of its particles in
    // pieces of 1-3 particles (too small for a contour), more than at its first evaluation: the phase is dispersing
    // below the particle scale, and the volumes of the stability record (of particles) do not show it. Empty otherwise.
    std::string dispersalNote() const;

private:
    std::string interfaceFile(double time) const;  // postProcessing/<name>/<time>/interface.vtp
    FunctionObject f_;
    std::string caseDir_;
    PhysicalProperties physics_;
    GenerateSettings generate_;
    double energyReference_ = 0;
    bool haveReference_ = false;
    BubbleSettings settings_;
    std::vector<Vec<D>> probes_;     // probes: the points, their index column and the kernel radius
    std::vector<double> probeIndex_;
    double probeRadius_ = 0;
    double l0_;
    Vec<D> up_;
    BubbleTracker<D> tracker_;
    double next_;
    // the pieces of the last evaluation: all, those of 1-3 particles, their particles and the phase's
    struct Pieces { int all = 0, tiny = 0; long tinyParticles = 0, particles = 0; double time = 0; };
    Pieces first_, last_;
    bool evaluated_ = false;
};

// The bubbles.csv header, shared by the utility and the function object.
const char* bubblesCsvHeader();
// One CSV row per bubble at time t, in that header's columns.
template <int D>
std::string bubblesCsvRows(double t, const std::vector<Bubble<D>>& bubbles);
// The dispersed phase: the one named, or the lightest (of equal densities the later listed: templates list the
// continuous phase first). An unknown name is an InputError naming `where`.
int dispersedPhase(const PhysicalProperties& phys, const std::string& name, const std::string& where);
// The unit vector against gravity (y when there is no gravity).
template <int D>
Vec<D> upwardDirection(const PhysicalProperties& phys);

} // namespace mmps
