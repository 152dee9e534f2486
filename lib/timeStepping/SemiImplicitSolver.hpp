// The semi-implicit MPS time step (paper section 2.3) and the run loop around it.
// The step is assembled from the models the scene needs; the log lists them.
#pragma once
#include "backends/cuda/DeviceStep.hpp"
#include "caseIO/CaseSettings.hpp"
#include "models/Collision.hpp"
#include "models/FreeSurface.hpp"
#include "models/ParticleShifting.hpp"
#include "models/SurfaceTension.hpp"
#include "models/Viscosity.hpp"
#include "models/ViscousStress.hpp"
#include "neighbours/CellGrid.hpp"
#include "neighbours/NeighbourList.hpp"
#include "operators/ParticleView.hpp"
#include "particles/ParticleSet.hpp"
#include "preprocessing/ParticleGenerator.hpp"
#include "postProcessing/FunctionObjects.hpp"
#include "pressure/PressurePoisson.hpp"
#include "models/ImplicitViscosity.hpp"
#include "timeStepping/StabilityMonitor.hpp"
#include "output/ParticleIO.hpp"
#include "output/RunState.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace mmps {

// Which parts of the step run for this scene.
struct ActiveModels {
    bool viscosity = false;     // some phase has mu > 0
    bool implicitViscosity = false; // mpsSchemes viscosity.scheme: implicit
    bool pressurePredictor = false; // implicit, with viscosity.pressurePredictor
    bool viscousStressTranspose = false; // viscosity.stress: full, and the phases' viscosities differ
    ViscosityMean viscosityMean = ViscosityMean::harmonic; // viscosity.interfaceMean (the pairs of Eq. 4)
    bool gravity = false;       // |g| > 0
    bool freeSurface = false;   // the fluid does not fill the box
    PressureGradientScheme pressureGradient; // mpsSchemes pressureGradient
    bool collision = false;
    bool particleShifting = false; // mpsSchemes particleShifting.enabled (not in the paper)
    bool densitySmoothing = false; // several phases present and densitySmoothing.enabled
    bool localWallDensity = false; // phases of different densities present and wallDensity: local
    bool densityPartAwayFromSurface = false; // a free surface and freeSurface.densityPart: awayFromSurface
    bool surfaceTension = false;   // sigma > 0 between two phases that are present
    bool laplaceJump = false;      // surfaceTension.model: pressureJump (the jump in Eqs. 12-13 replaces Eq. 14)
    bool interfaceRepulsion = false; // surfaceTension.repulsion > 0 (in pressureGradient.repulsion)
    bool compressible = false;     // a compressible phase is present (Eq. 11)
    bool compressiblePaper = false; // compressibility.term: paper
    double densityRelaxationTime = 0; // mpsSchemes densityRelaxationTime: gamma of Eq. (10) = dt / it per step
    bool wendlandSource = false;    // mpsSchemes sourceKernel: wendland (Eq. 10 with the smooth kernel)
    bool restPressure = false;      // compressibility.restState: equilibrium
    bool acousticDamping = false;   // compressibility.acousticDamping > 0
    std::string describe() const;
};

// What a scene's particles hold, as far as the choice of models needs it. sceneContents throws an InputError where
// the scene cannot run: no fluid, a phase index outside constant/physicalProperties, or an incompressible fluid that
// fills the closed box (its pressure level undefined). The solver's set-up calls it, and so does
// mmpsSolver -checkDictionaries on the particles mmpsGenerate would write, before Allrun's cleanCase removes results.
struct SceneContents {
    std::vector<char> phasePresent;  // per phase of constant/physicalProperties
    int phasesPresent = 0;
    bool freeSurface = false;        // the fluid leaves part of the box empty
    bool compressible = false;       // a compressible phase is present (Eq. 11)
};
template <int D>
SceneContents sceneContents(const CaseSettings& s, const ParticleSet<D>& ps, const LatticeBox& box);

// Wall-clock seconds spent per part of the step.
struct StepTimers {
    double neighbourSearch = 0, forces = 0, ppeAssembly = 0, ppeSolve = 0, output = 0, total = 0;
};

template <int D>
class SemiImplicitSolver {
public:
    // `restart`: the run state saved with the start time directory (nullptr for a first start).
    SemiImplicitSolver(const CaseSettings& settings, ParticleSet<D> particles, double startTime,
                       const RunState* restart = nullptr);

    // Runs to endTime, writing time directories at writeInterval; logs progress and the summary.
    // SIGINT/SIGTERM or stopAt: writeNow write the current time and return; controlDict edits take effect at
    // the next step. A SolverError writes the last good state (T/) and the failing one (T.failed/) and rethrows.
    void run();
    // One step of size dt.
    void advance(double dt);
    // dt from the Courant, viscous and gravity limits, capped by deltaT.
    // The step's limit, and in limitKey the controlDict key of the limit that set it (stepAdvice).
    double stableTimeStep(std::string& limitKey) const;
    std::string stepAdvice() const;
    std::string limitAdvice() const;
    double gravityTimeStep() const;  // the Courant limit of a particle starting from rest under g (0 without gravity)  // stepAdvice's part for the limit that set the step
    // The point arrays of the last step's passes (number density, free surface, density, curvature) where the scene
    // has them, for a time directory or a failing state; `surface` holds the free-surface flags as numbers.
    ExtraFields stepFields(std::vector<double>& surface) const;
    std::string compactionAdvice(double largestDt) const;  // for a phase that lost volume (StabilityMonitor::warnings)
    std::string restartSetting(double t) const;  // the startFrom that continues from the time directory of t

    const ParticleSet<D>& particles() const { return ps_; }
    double time() const { return time_; }
    long steps() const { return steps_; }
    const ActiveModels& models() const { return models_; }
    const MpsConstants& constants() const { return c_; }
    const StepTimers& timers() const { return timers_; }
    const PpeResult& lastPpe() const { return lastPpe_; }
    const std::vector<double>& numberDensity() const { return n_; }
    const std::vector<double>& density() const { return rho_; }
    const std::vector<double>& curvature() const { return curvature_.kappa; }
    // Sound speed per phase (0 for incompressible phases).
    const std::vector<double>& soundSpeed() const { return soundSpeed_; }

private:
    ParticleView<D> view(const std::vector<Vec<D>>& velocity) const;
    double compressibleMemory(double dt) const;
    void assemblePressureEquation(const ParticleView<D>& v, double dt, double gamma, double memory, bool damping,
                                  bool laplaceJump);
    PressureGradientScheme gradientScheme() const;  // models_.pressureGradient with this step's Laplace jump
    void relaxPressure(double dt);
    void computeRestPressure();
    void updateMaterial();
    void updateDensity();
    void chooseSoundSpeeds();
    void buildGrid(const char* stage);
    void buildNeighbourList();
    void checkState() const;
    void checkViscousSolve() const;
    void checkPpeSolve() const;
    [[noreturn]] void nonFinite(int i) const;
    void advanceOnDevice(double dt);
    cuda::DeviceStepSetup<D> deviceSetup() const;
    void syncFromDevice();
    void write() const;
    RunState runState(double time, long step) const;
    void writeState(const std::string& dir, const ParticleSet<D>& ps, const RunState& state) const;
    template <class WriteParticles>
    void commitTimeDirectory(const std::string& dir, const RunState& state, WriteParticles&& write) const;
    bool rereadControlDict();
    void checkSpeed(double maxSpeed);
    void executeFunctions(bool writeTime);
    void reportRun(double wallSeconds, long startSteps, const std::string& end);
    void monitorStability(double dt);
    double characteristicPressure() const;
    std::string particleDescription(int i) const;

    CaseSettings s_;
    ParticleSet<D> ps_;
    LatticeBox box_;
    MpsConstants c_;
    BoxWalls<D> walls_;
    FreeSurfaceCriterion surfaceCriterion_;
    CollisionParameters collision_;
    ShiftingParameters shifting_;
    Vec<D> gravity_;
    double maxKinematicViscosity_ = 0;
    double capillaryTimeStep_ = 0;  // 0: no surface tension
    double capillaryOhnesorge_ = 0; // the smallest mu / sqrt(rho sigma l0) of the phases of a pair with sigma > 0
    SurfaceTensionTable surfaceTension_;
    SurfaceTensionParameters surfaceParameters_;
    std::vector<double> soundSpeed_;
    std::vector<double> dampingTime_;  // per phase, zeta / (rho C_s^2) (compressibility.acousticDamping)
    std::vector<double> previousPressure_;
    bool writeStartState_ = false;  // the first start computed the rest pressure: write it to the start directory
    ActiveModels models_;
    std::unique_ptr<CellGrid<D>> grid_;
    // The neighbours within the grid's cell size, found once per arrangement for the passes of the step
    // (NeighbourList); listCurrent_: built at the present positions (any move or grid build clears it).
    NeighbourList<D> list_;
    bool useList_ = false, listCurrent_ = false;
    double listRadius_ = 0, listInnerRadius_ = 0;
    PressurePoisson<D> ppe_;
    PpeResult lastPpe_;
    std::unique_ptr<ImplicitViscosity<D>> implicitViscosity_;
    SolveResult lastViscousSolve_;
    std::vector<Vec<D>> explicitAcceleration_;
    std::vector<VelocityGradient<D>> gradU_;  // viscosity.stress: full
    // per-particle work arrays of the step
    std::vector<double> phaseRho_, rho_, mu_, n_, source_, compressibleDiagonal_, smoothedRho_;
    std::vector<int> neighbourCount_;
    std::vector<char> surface_, inSystem_;
    CurvatureField<D> curvature_;
    std::vector<Vec<D>> uStar_, uNew_, shift_;
    std::vector<InRunFunction<D>> functions_;
    std::unique_ptr<StabilityMonitor> monitor_;
    double pressureScale_ = 0;  // characteristicPressure() at the first start, kept by restarts
    RunState restart_;          // what the start time directory held (functions, monitor volumes)
    bool restarted_ = false;
    // The state before the current step, written as the last good time when the step fails: the particles and
    // the run state of that time (its next write time, the functions' next evaluations and bubble ids), so that a
    // restart from it writes and evaluates what the run would have.
    ParticleSet<D> lastGood_;
    RunState lastGoodState_;
    std::filesystem::file_time_type controlDictStamp_{};
    double nextWrite_ = 0;  // the write time the steps head for (run())
    bool extrapolatedGuess_ = false;  // mpsSolution pressure.initialGuess: extrapolated (the CPU step)
    std::string dtLimit_ = "deltaT";          // the controlDict key whose limit set the last time step
    std::string goodDtLimit_ = "deltaT";      // ... the one from the last good state (stepAdvice)
    mutable int ppeWarnings_ = 0, viscousWarnings_ = 0;  // unconverged solves warned of (checkPpeSolve)
    std::string pendingAtRestart_;  // the start-only controlDict entries changed during the run (reported once)
    double time_ = 0;
    long steps_ = 0;
    mutable StepTimers timers_;
    // backend: cuda: the particles live on the device; ps_ and the step fields are copied back when the
    // host needs them (writes, function objects, failures), and hostCurrent_ says whether they are.
    std::unique_ptr<cuda::DeviceStep<D>> device_;
    bool hostCurrent_ = true;
};

extern template class SemiImplicitSolver<2>;
extern template class SemiImplicitSolver<3>;

} // namespace mmps
