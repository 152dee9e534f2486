// The CUDA backend's step: the particle arrays live on the GPU and every part of the semi-implicit step runs
// there, from the per-particle functions the CPU backend runs ("kernels once, two launchers"). This header is
// plain C++ (no CUDA types), so that the solver includes it in every build; in a build without nvcc the
// implementation (NoDevice.cpp) reports that there is no device.
#pragma once
#include "caseIO/CaseSettings.hpp"
#include "models/Collision.hpp"
#include "models/FreeSurface.hpp"
#include "models/ParticleShifting.hpp"
#include "models/PressureGradient.hpp"
#include "models/SurfaceTension.hpp"
#include "models/Viscosity.hpp"
#include "operators/ParticleView.hpp"
#include "particles/ParticleSet.hpp"

#include <memory>
#include <string>
#include <vector>

namespace mmps::cuda {

// True where this build has the CUDA backend and a device is present; `description` then names the device,
// otherwise it says why not (no nvcc at build time, no device, driver error).
bool deviceAvailable(std::string& description);

// What the step needs besides the particles; fixed for the run (the solver fills it from the case).
template <int D>
struct DeviceStepSetup {
    MpsConstants c;
    BoxWalls<D> walls;
    Vec<D> gravity;
    bool viscosity = false, implicitViscosity = false, densitySmoothing = false, surfaceTension = false;
    bool localWallDensity = false;  // mpsSchemes wallDensity: local (DensitySmoothing.hpp wallDensity)
    bool densityPartAwayFromSurface = false;  // mpsSchemes freeSurface.densityPart: awayFromSurface
    bool pressurePredictor = false;  // viscosity.pressurePredictor with the implicit scheme
    bool viscousStressTranspose = false;  // viscosity.stress: full (models/ViscousStress.hpp)
    ViscosityMean viscosityMean = ViscosityMean::harmonic;  // viscosity.interfaceMean (models/Viscosity.hpp)
    bool laplaceJump = false;  // surfaceTension.model: pressureJump (LaplaceJump in SurfaceTension.hpp)
    bool compressible = false, freeSurface = false, collision = false;
    PressureGradientScheme pressureGradient;
    bool particleShifting = false;
    ShiftingParameters shifting;
    double gamma = 0, densitySelfWeight = 0;
    double densityRelaxationTime = 0;  // > 0: gamma = dt / densityRelaxationTime per step (SchemeSettings::gammaAt)
    bool wendlandSource = false;  // sourceKernel: wendland (mixedSource in models/PressureGradient.hpp)
    bool mixedCompressibleTerm = false;  // P^n carries 1 - gamma in the compressible term (SemiImplicitSolver::compressibleMemory)
    FreeSurfaceCriterion surfaceCriterion;
    CollisionParameters collisionParameters;
    SurfaceTensionTable table;
    SurfaceTensionParameters surface;
    std::vector<double> phaseRho, phaseMu, soundSpeed;  // per phase
    bool acousticDamping = false;
    std::vector<double> dampingTime;                      // per phase (SemiImplicitSolver::relaxPressure)
    double wallRho = 0, wallMu = 0;                       // walls and dummies: the densest phase's values
    Vec<D> gridLower, gridUpper;
    double cellSize = 0;
    SolutionSettings ppe, viscous;                        // tolerance and maxIter; CG with a Jacobi preconditioner
};

struct DeviceSolve {
    int iterations = 0;
    double residual = 0;  // |b - A x| / |b|
    bool converged = true;
};

// What one step reports to the host, which runs the same checks as for the CPU step.
struct DeviceStepReport {
    DeviceSolve ppe, viscous;
    int unknowns = 0;
    int outside = -1;            // the first particle outside the grid, or -1
    const char* stage = "";      // where it was found
    int nonFinite = -1;          // a particle with NaN or Inf after the step, or -1
    double neighbourSearch = 0, forces = 0, ppeAssembly = 0, ppeSolve = 0;  // seconds
};

struct DeviceStability {
    double maxSpeed = 0, minDistance = 0;  // minDistance in metres (0 if no pair)
    int stranded = 0;
    int outside = -1;
    std::vector<double> phaseVolume;
};

template <int D>
struct DeviceState;  // the device arrays (DeviceStep.cu)

template <int D>
class DeviceStep {
public:
    DeviceStep(const DeviceStepSetup<D>& setup, const ParticleSet<D>& particles);
    ~DeviceStep();
    DeviceStep(const DeviceStep&) = delete;
    DeviceStep& operator=(const DeviceStep&) = delete;

    // One step of size dt; `reorder` sorts the particle arrays by cell first (as the CPU step does every 20 steps).
    DeviceStepReport advance(double dt, bool reorder);
    double maxSpeed() const;
    // Minimum distance, largest speed, stranded particles and phase volumes (from the step's n*).
    DeviceStability stability();
    // Copies the particles (and, where asked, the step's number density, density, curvature and PPE row mask) to
    // the host.
    void download(ParticleSet<D>& ps, std::vector<double>* numberDensity = nullptr, std::vector<double>* density = nullptr,
                  std::vector<double>* curvature = nullptr, std::vector<char>* inSystem = nullptr) const;
    // The state before a step stays on the device; the host copies it only when the step fails.
    void keepGood();
    void downloadGood(ParticleSet<D>& ps) const;

private:
    std::unique_ptr<DeviceState<D>> impl_;
};

} // namespace mmps::cuda
