// The settings of a case, read and checked from its five dictionaries.
// Each struct documents its keys; the README's dictionary reference lists the same keys and defaults.
#pragma once
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace mmps {

enum class BoundaryType { noSlip, freeSlip };

// system/controlDict functions: computations run during the solve at their own interval (OpenFOAM's function
// objects). Each writes postProcessing/<name>.csv, the same file and columns as the utility of its type.
struct FunctionObject {
    std::string name;             // the key under functions: also the output file name
    std::string type;             // bubbles | pressureJump | energy | probes (the computations of mmpsBubbles,
                                  // mmpsPressureJump, mmpsEnergy, mmpsSample -at)
    double interval = 0;          // simulated time between evaluations, > 0
    std::string phase;            // bubbles: the dispersed phase (empty: the lightest)
    double linkDistance = 1.5;    // bubbles: linking distance / l0
    double smoothingRadius = 3.0; // bubbles: phase-field radius / l0
    double band = 4.0;            // pressureJump: the interface band left out of the means / l0
    std::vector<std::vector<double>> points;  // probes: the points sampled (mmpsSample -at), dimension D each
    double radius = 0;            // probes: the interpolation kernel's radius / l0 (0: reGradient)
    bool operator==(const FunctionObject& o) const {
        return name == o.name && type == o.type && interval == o.interval && phase == o.phase &&
               linkDistance == o.linkDistance && smoothingRadius == o.smoothingRadius && band == o.band &&
               points == o.points && radius == o.radius;
    }
};

// system/controlDict
struct ControlSettings {
    double endTime = 0;        // required, >= 0
    double deltaT = 0;         // required, > 0: the largest time step
    double writeInterval = 0;  // required, > 0: simulated time between written time directories
    double maxCourant = 0.2;   // dt <= maxCourant l0 / |u|max
    double maxDiffusion = 0.1; // dt <= maxDiffusion l0^2 / nu_max (explicit viscosity)
    double maxCapillary = 1.0; // dt <= maxCapillary sqrt(rho_light l0^3 / (2 pi sigma)) (surface tension)
    std::string backend = "cpu"; // cpu | cuda | auto (mmpsSolver resolves auto to cpu or cuda)
    std::string backendDevice;   // the CUDA device's name, set by mmpsSolver
    int threads = 0;             // 0: all cores
    double logInterval = 2.0;    // wall seconds between progress lines
    std::vector<FunctionObject> functions;
    // Where the run starts: firstTime (the earliest time directory), latestTime (a restart), or startTime.
    std::string startFrom = "firstTime";
    double startTime = 0;        // with startFrom: startTime, the time directory to start from
    // endTime: run to endTime; writeNow: write the current time and stop (set while the run goes, the solver
    // re-reads controlDict when it changes, as OpenFOAM's runTimeModifiable).
    std::string stopAt = "endTime";
    // Divergence guard: the run ends (last good and failing states written) when |u|max exceeds maxSpeedRatio
    // times the physical speed bound sqrt(2 dP / rho_max); 0 switches the guard off.
    double maxSpeedRatio = 10;
    // Extra point fields in T/particles.vtu on request: vorticity (2D: the z component; 3D: vorticityX/Y/Z) and
    // density (the smoothed density of Eq. 3; written anyway when density smoothing runs).
    std::vector<std::string> writeFields;
};

// The gamma of Eq. (10) in a step of length dt: the given gamma, or dt / relaxationTime (at most 1) when a
// relaxation time is given (mpsSchemes densityRelaxationTime).
inline double mixedSourceGamma(double gamma, double relaxationTime, double dt) {
    return relaxationTime > 0 ? std::min(1.0, dt / relaxationTime) : gamma;
}

// system/mpsSchemes
struct SchemeSettings {
    double reGradient = 2.1;   // r_e / l0 of number density, gradient and divergence (Eqs. 5, 6)
    double reLaplacian = 3.1;  // r_e / l0 of the Laplacian (Eqs. 4, 7, 13)
    double gamma = 0.01;       // blending of the mixed PPE source term, Eq. (10)
    // s; > 0 replaces gamma by dt / densityRelaxationTime (at most 1) in every step. Why: Eq. (10) takes back gamma of
    // the number-density error per step, so a fixed gamma relaxes it with the time constant dt / gamma and the model
    // changes with the time step (README "The method as implemented").
    double densityRelaxationTime = 0;
    // The kernel of the PPE source's divergence and number density (Eq. 10): eq9 (the paper's Eqs. 6 and 9) or
    // wendland (a smooth kernel of the same radius, whose number density particle disorder does not bias;
    // not in the paper, Kernel.hpp).
    std::string sourceKernel = "eq9";
    // The density of the wall particles in the interparticle densities of Eqs. (12)-(13), where the paper is silent:
    // "local", the mean of the fluid beside them (DensitySmoothing.hpp wallDensity), or "densest", the densest phase's.
    std::string wallDensity = "local";
    // The gamma of Eq. (10) in a step of length dt.
    double gammaAt(double dt) const { return mixedSourceGamma(gamma, densityRelaxationTime, dt); }
    // Free-surface detection, documented in freeSurface.hpp
    double surfaceDensityRatio = 0.97;
    double surfaceNeighbourRatio = 0.85;
    double surfaceSplashRatio = 0.8;
    // Where the number-density part of Eq. (10) acts: "everywhere" (the paper) or "awayFromSurface", not on particles
    // with a free-surface particle within reGradient, whose number density is short by the kernel's cut support, not
    // by compression (PressureGradient.hpp besideFreeSurface).
    std::string surfaceDensityPart = "everywhere";
    bool stabilisingTerm = true; // the P'_min term of Eq. (12)
    bool correctiveMatrix = false; // Khayyer & Gotoh (2011) correction of the gradient (PressureGradient.hpp)
    bool collision = true;       // Eqs. (20)-(21)
    double collisionAlpha = 0.85;
    double collisionEpsilon = 0.2;
    // Fickian particle shifting (not in the paper, ParticleShifting.hpp): dr = -A l0 |u| dt grad C, capped.
    bool particleShifting = false;
    double shiftingCoefficient = 2.0;  // A
    double shiftingMaxShift = 0.1;     // cap of |dr| per step, in l0
    // Multi-density model, Eq. (3): run only where several phases are present.
    bool densitySmoothing = true;
    double densitySelfWeight = 1.0;  // W_self / n0
    // Surface tension, section 2.5. csf: the body force of Eq. (14); pressureJump: the same curvature's Laplace jump
    // carried by the pressure of Eqs. (12)-(13) (not the paper's form; LaplaceJump in SurfaceTension.hpp).
    std::string surfaceTensionModel = "csf";
    // Radius r_s / l0 of the Gaussian colour smoothing, Eq. (16).
    double surfaceSmoothingRadius = 3.1;
    double surfaceFitRadius = 3.1;  // r / l0 of the least-squares Taylor fit of Eq. (17)
    // epsilon of the repulsion epsilon sigma / l0 between particles of two phases (InterfaceRepulsion; not in the
    // paper); 0: off.
    double surfaceRepulsion = 0;
    // The viscous term of Eq. (4): explicit (the paper; dt <= maxDiffusion l0^2 / nu) or implicit (backward Euler,
    // a symmetric solve per velocity component with mpsSolution's viscosity settings).
    std::string viscosityScheme = "explicit";
    // With the implicit scheme: the solve carries the previous step's pressure acceleration -(1/rho) grad P^n
    // (Eq. 12), taken out again before the projection, as OpenFOAM's momentum predictor carries -grad p. Without
    // it the viscous stress acts on u* without the pressure's jump at a density interface, a splitting error of
    // order dt that grows with the density ratio (doc/validation.md, bench/stokesDrop.sh).
    bool viscosityPressurePredictor = true;
    // The viscous stress: laplacian (Eq. 4, div(mu grad u), the paper) or full, which adds div(mu grad u^T) where
    // the viscosity jumps (models/ViscousStress.hpp; not in the paper), explicitly with either scheme.
    std::string viscosityStress = "laplacian";
    // The viscosity of a pair of particles in Eq. (4): harmonic (the paper) or arithmetic (models/Viscosity.hpp,
    // interparticleViscosity; not in the paper).
    std::string viscosityInterfaceMean = "harmonic";
    // Compressible phases, Eq. (11): sound speed per phase name; phases not listed take
    // C_s = sqrt(dP / (rho_phase densityVariation)), dP the scene's pressure scale (README, soundSpeedRule).
    std::vector<std::pair<std::string, double>> soundSpeed;
    double densityVariation = 0.01;
    // The compressible term of Eq. (11): "paper" (default), P^{n+1}/(rho C_s^2 dt^2) on the diagonal; "mixed" adds
    // -(1 - gamma) P^n/(rho C_s^2 dt^2) to it (on the source): the divergence part of the mixed source in rate form,
    // the density part in the equation of state (README, "The method as implemented").
    std::string compressibleTerm = "paper";
    // The state in which a compressible phase is unstressed: "lattice" (default), every particle at P = 0, so a
    // liquid column at rest first compresses under its own weight (an acoustic oscillation that the step does not
    // damp); "equilibrium", the initial particles at rest under gravity and surface tension, whose pressure the
    // solver computes at the first start (each particle's restPressure, README "The method as implemented").
    std::string compressibleRestState = "lattice";
    // Bulk viscosity of compressible phases as the damping ratio xi of the box's lowest acoustic mode (wavenumber
    // pi/L): zeta = 2 xi rho C_s L / pi. 0: none (README "The method as implemented").
    double acousticDamping = 0;
};

// system/mpsSolution
struct SolutionSettings {
    std::string solver = "CG";                          // CG | CHOLMOD
    std::string preconditioner = "IC0";                 // IC0 | incompleteCholesky | diagonal | none (CG only)
    std::string ordering = "natural";                   // natural | AMD: the incomplete Cholesky factor's ordering
    double tolerance = 1e-8;                            // relative residual |b - A x| / |b|
    // CG's start (pressure only): previous (the last step's solution) or extrapolated (2 x^n - x^(n-1), the CPU)
    std::string initialGuess = "previous";
    int maxIter = 2000;
};

struct Region {
    std::string type;             // box | circle | sphere | ellipse | ellipsoid | cylinder | polygon
    std::vector<double> min, max; // box
    std::vector<double> centre;   // circle, sphere, ellipse, ellipsoid
    std::vector<double> semiAxes; // ellipse, ellipsoid: along x, y (, z)
    std::vector<std::vector<double>> vertices; // polygon (2D): the outline, in order
    std::vector<double> base, axis; // cylinder: base centre, axis vector (its length is the height)
    double radius = 0;
    bool empty = false;           // empty: removes particles (a free surface above the fluid)
    int phase = -1;               // index into PhysicalProperties::phases
    std::vector<double> velocity; // initial velocity
    // Taylor-Green vortices added to the initial velocity (box regions): amplitude U (0: none) and vortex cell L,
    // anchored at the box's min corner (README "system/generateDict").
    double taylorGreenAmplitude = 0, taylorGreenCell = 0;
    std::string where;            // "regions[i]" for messages
    int line = 0;
};

// system/generateDict
struct GenerateSettings {
    int dimension = 2;
    double spacing = 0;                 // l0, required > 0
    std::vector<double> domainMin, domainMax;
    BoundaryType boundary[3][2] = {{BoundaryType::noSlip, BoundaryType::noSlip},
                                   {BoundaryType::noSlip, BoundaryType::noSlip},
                                   {BoundaryType::noSlip, BoundaryType::noSlip}};
    std::vector<Region> regions;
    // Fluid particles moved off the lattice by jitter l0 u, u uniform in [-1, 1] per component (seeded): breaks the
    // lattice's mirror symmetry, which holds particles on a symmetry axis (README, "Case templates").
    double jitter = 0;
    int jitterSeed = 1;
};

struct Phase {
    std::string name;
    double rho = 0;
    double mu = 0;
    bool compressible = false;
};

struct SurfaceTensionPair {
    int phaseA = -1, phaseB = -1;
    double sigma = 0;
};

// constant/physicalProperties
struct PhysicalProperties {
    std::vector<double> gravity;
    std::vector<Phase> phases; // document order: a particle's phase is its index here
    std::vector<SurfaceTensionPair> surfaceTension;
    int phaseIndex(const std::string& name) const;
};

struct CaseSettings {
    std::string caseDir;
    // When system/controlDict was read (taken before reading it): the solver re-reads the file once it is newer.
    std::filesystem::file_time_type controlDictTime{};
    ControlSettings control;
    SchemeSettings schemes;
    SolutionSettings solution;           // mpsSolution pressure
    SolutionSettings viscositySolution;  // mpsSolution viscosity (implicit viscosity)
    GenerateSettings generate;
    PhysicalProperties physics;
};

// Readers: each checks its keys, types and ranges and throws InputError naming file and key.
PhysicalProperties readPhysicalProperties(const std::string& caseDir, int dimension);
SchemeSettings readSchemes(const std::string& caseDir);
GenerateSettings readGenerateDict(const std::string& caseDir, const PhysicalProperties* phases);
ControlSettings readControlDict(const std::string& caseDir);
// The case's dimension: the length of domain.min in system/generateDict.
int readDimension(const std::string& caseDir);
// One block of system/mpsSolution: pressure or viscosity.
SolutionSettings readSolution(const std::string& caseDir, const std::string& block = "pressure");
// Reads all five dictionaries (the solver's view of a case).
CaseSettings readCase(const std::string& caseDir);

const char* toString(BoundaryType b);

} // namespace mmps
