#include "timeStepping/SemiImplicitSolver.hpp"

#include "backends/CpuLauncher.hpp"
#include "caseIO/Dictionary.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "models/DensitySmoothing.hpp"
#include "models/ImplicitViscosity.hpp"
#include "models/PressureGradient.hpp"
#include "models/Viscosity.hpp"
#include "operators/MpsOperators.hpp"
#include "output/ParticleIO.hpp"

#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

namespace fs = std::filesystem;

namespace mmps {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct ScopedTimer {
    double& acc;
    Clock::time_point t0 = Clock::now();
    explicit ScopedTimer(double& a) : acc(a) {}
    ~ScopedTimer() { acc += seconds(t0, Clock::now()); }
};

std::string formatDuration(double s) {
    char buf[64];
    if (!(s < 1e7)) return "more than 100 days";  // a stalled step: int(s) would overflow
    if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
    else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
    else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
    return buf;
}
} // namespace

std::string ActiveModels::describe() const {
    std::string s;
    auto add = [&](bool on, const char* name) {
        if (on) s += std::string(s.empty() ? "" : ", ") + name;
    };
    add(gravity, "gravity");
    add(densitySmoothing, "density smoothing (Eq. 3)");
    add(densityPartAwayFromSurface, "no number-density part of Eq. (10) beside the free surface "
                                    "(freeSurface.densityPart: awayFromSurface, not the paper's)");
    add(localWallDensity, "wall particles at the density of the fluid beside them (wallDensity: local, where the paper is silent)");
    add(surfaceTension && !laplaceJump, "surface tension (CSF Eq. 14, colour Eqs. 15-16, CCSF curvature Eqs. 18-19)");
    add(laplaceJump, "surface tension (the Laplace jump of the CCSF curvature, Eqs. 16-19, carried by Eqs. 12-13: "
                     "surfaceTension.model pressureJump, not the paper's Eq. 14)");
    add(interfaceRepulsion, "repulsion between particles of two phases (surfaceTension.repulsion: epsilon sigma / l0 "
                            "in the pairs of Eq. 12, not in the paper)");
    add(viscosity && !implicitViscosity, "viscosity (Eq. 4, mirror walls Eqs. 22-23, explicit)");
    add(viscosity && implicitViscosity && !pressurePredictor, "viscosity (Eq. 4, mirror walls Eqs. 22-23, implicit backward Euler)");
    add(pressurePredictor, "viscosity (Eq. 4, mirror walls Eqs. 22-23, implicit backward Euler with the previous "
                           "step's pressure acceleration)");
    add(viscosity && viscosityMean == ViscosityMean::arithmetic,
        "arithmetic-mean interparticle viscosity (viscosity.interfaceMean, not the paper's harmonic mean)");
    add(viscousStressTranspose, "viscous stress transpose part div(mu grad u^T) at the viscosity jumps (explicit; "
                                "viscosity.stress full, not in the paper)");
    s += std::string(s.empty() ? "" : ", ") + "PPE mixed source (Eqs. 10, 13";
    if (densityRelaxationTime > 0) {
        char buf[96];
        std::snprintf(buf, sizeof buf, ", gamma = dt / %g s in every step: densityRelaxationTime", densityRelaxationTime);
        s += buf;
    }
    if (wendlandSource) s += ", divergence and number density of the Wendland kernel: sourceKernel, not the paper's";
    s += ")";
    add(compressible && !compressiblePaper, "compressible term (Eq. 11, mixed form)");
    add(compressible && compressiblePaper, "compressible term (Eq. 11, the paper's form)");
    add(restPressure, "compressible phases unstressed in the initial equilibrium (restState)");
    add(acousticDamping, "acoustic damping of the compressible phases (bulk viscosity)");
    add(freeSurface, "free-surface detection");
    s += ", pressure gradient (Eq. 12";
    s += pressureGradient.stabilisingTerm ? " with stabilising term" : "";
    s += pressureGradient.correctiveMatrix ? ", corrective matrix of Khayyer & Gotoh 2011)" : ")";
    add(collision, "collision (Eqs. 20-21)");
    add(particleShifting, "particle shifting (Lind et al. 2012; not in the paper)");
    return s;
}

template <int D>
SceneContents sceneContents(const CaseSettings& s, const ParticleSet<D>& ps, const LatticeBox& box) {
    SceneContents scene;
    scene.phasePresent.assign(s.physics.phases.size(), 0);
    std::size_t fluid = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != fluidKind) continue;
        ++fluid;
        if (ps.phase[i] < 0 || ps.phase[i] >= int(scene.phasePresent.size()))
            throw InputError("0/particles.vtu", "phase", 0,
                             "particle " + std::to_string(ps.id[i]) + " has phase " + std::to_string(ps.phase[i]) +
                                 " but constant/physicalProperties lists " + std::to_string(scene.phasePresent.size()) +
                                 " phases; re-run mmpsGenerate");
        scene.phasePresent[ps.phase[i]] = 1;
    }
    if (fluid == 0) throw InputError("0/particles.vtu", "", 0, "the case has no fluid particles; check the regions of system/generateDict");
    std::size_t sites = 1;
    for (int k = 0; k < D; ++k) sites *= std::size_t(box.cells[k]);
    scene.freeSurface = fluid < sites;
    for (std::size_t k = 0; k < scene.phasePresent.size(); ++k) {
        scene.phasesPresent += scene.phasePresent[k];
        if (scene.phasePresent[k] && s.physics.phases[k].compressible) scene.compressible = true;
    }
    if (!scene.freeSurface && !scene.compressible)
        throw InputError("constant/physicalProperties", "phases", 0,
                         "the incompressible fluid fills the closed box, so its pressure level is undefined; "
                         "leave part of the box empty (an empty region in system/generateDict) or mark a phase "
                         "compressible: true (Eq. 11); a box at rest then stays still with system/mpsSchemes "
                         "compressibility {restState: equilibrium, acousticDamping: 1, term: mixed} (as in "
                         "caseTemplates/risingBubble2D), and its pressure level is the compressible phases' own");
    return scene;
}

template <int D>
SemiImplicitSolver<D>::SemiImplicitSolver(const CaseSettings& s, ParticleSet<D> particles, double startTime,
                                          const RunState* restart)
    : s_(s), ps_(std::move(particles)), ppe_(s.solution), time_(startTime) {
    // writeNow is a request to a running solver; at the start it is the one left from stopping an earlier run, and
    // would stop this one before its first step.
    if (s_.control.stopAt == "writeNow")
        throw InputError("system/controlDict", "stopAt", 0, "is writeNow, which stops a run at once (left from stopping "
                                                            "the run before?); set stopAt: endTime to run");
    if (restart) restart_ = *restart, restarted_ = true, steps_ = restart->step;
    const GenerateSettings& g = s_.generate;
    box_ = latticeBox(g, s_.schemes);
    const double l0 = g.spacing;
    c_.l0 = l0;
    const LatticeConstants kg = latticeConstants(D, l0, s_.schemes.reGradient * l0);
    const LatticeConstants kl = latticeConstants(D, l0, s_.schemes.reLaplacian * l0);
    c_.reG = kg.re, c_.n0G = kg.n0, c_.neighboursG = kg.neighbours;
    c_.n0WendlandG = kg.n0Wendland, c_.kappaWendlandG = kg.kappaWendland;
    c_.reL = kl.re, c_.n0L = kl.n0, c_.lambdaL = kl.lambda;

    for (int k = 0; k < D; ++k) {
        walls_.lower[k] = box_.lower[k];
        walls_.upper[k] = box_.upper[k];
        for (int side = 0; side < 2; ++side)
            walls_.tangentialSign[k][side] = g.boundary[k][side] == BoundaryType::noSlip ? -1.0 : 1.0;
    }
    surfaceCriterion_ = {s_.schemes.surfaceSplashRatio, s_.schemes.surfaceDensityRatio, s_.schemes.surfaceNeighbourRatio};
    collision_ = {s_.schemes.collisionAlpha * l0, s_.schemes.collisionEpsilon};
    shifting_.coefficient = s_.schemes.shiftingCoefficient, shifting_.maxShift = s_.schemes.shiftingMaxShift;
    shifting_.re = c_.reG, shifting_.l0 = l0;
    forEachLatticeNeighbour(D, l0, c_.reG, [&](double r, double) { shifting_.c0 += shiftingWeight(r, c_.reG); });
    double g2 = 0;
    for (int k = 0; k < D; ++k) gravity_[k] = s_.physics.gravity[k], g2 += gravity_[k] * gravity_[k];

    // Models this scene needs.
    const SceneContents scene = sceneContents(s_, ps_, box_);
    const std::vector<char>& phasePresent = scene.phasePresent;
    double muMin = 1e300, muMax = 0;
    for (std::size_t k = 0; k < phasePresent.size(); ++k) {
        const Phase& ph = s_.physics.phases[k];
        if (!phasePresent[k]) continue;
        if (ph.mu > 0) models_.viscosity = true;
        maxKinematicViscosity_ = std::max(maxKinematicViscosity_, ph.mu / ph.rho);
        muMin = std::min(muMin, ph.mu), muMax = std::max(muMax, ph.mu);
    }
    // viscosity.stress: full adds something only where the viscosity jumps.
    models_.viscousStressTranspose = models_.viscosity && s_.schemes.viscosityStress == "full" && muMax > muMin;
    // The mean matters only where the viscosity jumps; the log names it only then.
    models_.viscosityMean = s_.schemes.viscosityInterfaceMean == "arithmetic" && muMax > muMin ? ViscosityMean::arithmetic
                                                                                              : ViscosityMean::harmonic;
    models_.gravity = g2 > 0;
    models_.pressureGradient.stabilisingTerm = s_.schemes.stabilisingTerm;
    models_.pressureGradient.correctiveMatrix = s_.schemes.correctiveMatrix;
    models_.collision = s_.schemes.collision;
    models_.particleShifting = s_.schemes.particleShifting && s_.schemes.shiftingCoefficient > 0;
    models_.freeSurface = scene.freeSurface;
    const int phasesPresent = scene.phasesPresent;
    models_.compressible = scene.compressible;
    models_.compressiblePaper = s_.schemes.compressibleTerm == "paper";
    models_.densityRelaxationTime = s_.schemes.densityRelaxationTime;
    models_.wendlandSource = s_.schemes.sourceKernel == "wendland";
    models_.densitySmoothing = phasesPresent > 1 && s_.schemes.densitySmoothing;
    models_.densityPartAwayFromSurface = models_.freeSurface && s_.schemes.surfaceDensityPart == "awayFromSurface";
    {
        double rhoMin = 0, rhoMax = 0;
        for (std::size_t k = 0; k < phasePresent.size(); ++k)
            if (phasePresent[k]) {
                const double r = s_.physics.phases[k].rho;
                rhoMin = rhoMax > 0 ? std::min(rhoMin, r) : r, rhoMax = std::max(rhoMax, r);
            }
        models_.localWallDensity = s_.schemes.wallDensity == "local" && rhoMax > rhoMin;
        // The free-surface criterion reads every phase alike: a light phase enclosed by a heavier one spreads where
        // it should hold the enclosure's pressure and reads as free surface (p = 0). A user's bubble 0.4 R under a
        // free surface (Hysing case 2's, no air above) diverged so at t = 0.71-0.74 in every variant tried.
        if (models_.freeSurface && rhoMax > 10.0 * rhoMin) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "a phase %.3g times lighter than another beside a free surface: ", rhoMax / rhoMin);
            log::warning(std::string(buf) + "a bubble of it under the surface can read as free surface (p = 0) inside, "
                         "which made such runs diverge (README, \"Scenes no template covers\"); where the light phase is "
                         "a gas, give it the space above the liquid as well, in a box its particles fill");
        }
    }

    // Wall and dummy particles inside the box (a hand-made obstacle in particles.vtu): they hold the pressure and
    // the collisions off as walls do, but the viscous wall condition (mirror particles, Eqs. 22-23) is the box
    // planes' only, so the fluid slips along them without friction.
    {
        long inside = 0;
        std::size_t first = 0;
        for (std::size_t i = 0; i < ps_.size(); ++i) {
            if (ps_.kind[i] == fluidKind) continue;
            bool in = true;
            for (int k = 0; k < D; ++k)
                in = in && ps_.position[i][k] > box_.lower[k] + 0.25 * g.spacing && ps_.position[i][k] < box_.upper[k] - 0.25 * g.spacing;
            if (in && inside++ == 0) first = i;
        }
        if (inside > 0)
            log::warning(std::to_string(inside) + " wall or dummy particles lie inside the domain, away from the box's "
                         "walls (the first: " + particleDescription(int(first)) + "): they act as walls in the PPE and "
                         "the collision model, but the viscous wall condition (mirror particles, Eqs. 22-23) applies "
                         "at the box's planes only, so the fluid meets no friction at them (README, \"Scenes no "
                         "template covers\")");
    }

    // Surface tension: only between phases that are both present, with sigma > 0.
    const int phases = int(s_.physics.phases.size());
    surfaceTension_.phases = phases;
    for (const SurfaceTensionPair& st : s_.physics.surfaceTension) {
        if (!(st.sigma > 0) && phasePresent[st.phaseA] && phasePresent[st.phaseB])
            log::info("constant/physicalProperties: surfaceTension between " + s_.physics.phases[st.phaseA].name + " and " +
                      s_.physics.phases[st.phaseB].name + " has sigma 0: no surface tension acts there");
        if (!(st.sigma > 0) || !phasePresent[st.phaseA] || !phasePresent[st.phaseB]) continue;
        surfaceTension_.sigma[st.phaseA * phases + st.phaseB] = st.sigma;
        surfaceTension_.sigma[st.phaseB * phases + st.phaseA] = st.sigma;
        models_.surfaceTension = true;
        // Brackbill et al. (1992) capillary limit, dt <= sqrt(rho_avg l0^3 / (2 pi sigma)), with rho_avg the mean
        // density of the pair. Eq. (14)'s force is divided by each particle's phase density (SurfaceTension.hpp),
        // the light phase's on the light side of the band, so the lighter density stands in for the
        // mean: dt <= sqrt(rho_light l0^3 / (2 pi sigma)). With the mean, water/air at l0 = 2.54 mm (dt 1e-3)
        // diverged within ten steps; with the lighter density (dt 1.9e-4) it runs.
        const double rhoLight = std::min(s_.physics.phases[st.phaseA].rho, s_.physics.phases[st.phaseB].rho);
        const double dtc = std::sqrt(rhoLight * l0 * l0 * l0 / (2.0 * M_PI * st.sigma));
        capillaryTimeStep_ = capillaryTimeStep_ > 0 ? std::min(capillaryTimeStep_, dtc) : dtc;
        for (int ph : {st.phaseA, st.phaseB}) {
            const Phase& pp = s_.physics.phases[ph];
            const double oh = pp.mu / std::sqrt(pp.rho * st.sigma * l0);
            capillaryOhnesorge_ = capillaryOhnesorge_ > 0 ? std::min(capillaryOhnesorge_, oh) : oh;
        }
    }
    models_.laplaceJump = models_.surfaceTension && s_.schemes.surfaceTensionModel == "pressureJump";
    if (models_.surfaceTension) {
        surfaceParameters_.rs = s_.schemes.surfaceSmoothingRadius * l0;
        surfaceParameters_.rFit = s_.schemes.surfaceFitRadius * l0;
        surfaceParameters_.re = c_.reG;
        surfaceParameters_.n0 = c_.n0G;
        surfaceParameters_.minGradient = 1e-3 / l0;
        models_.interfaceRepulsion = s_.schemes.surfaceRepulsion > 0;
        models_.pressureGradient.repulsion.perSigma = s_.schemes.surfaceRepulsion / l0;
        models_.pressureGradient.repulsion.table = surfaceTension_;
    } else if (s_.schemes.surfaceRepulsion > 0) {
        log::warning("system/mpsSchemes: surfaceTension.repulsion is set, but no two phases present here have sigma > 0 "
                     "between them (constant/physicalProperties surfaceTension): it acts on nothing");
    }
    // The pressure scale (sound speeds, speed bound) is fixed by the first start, so that a restart continues
    // with the same sound speeds rather than ones from its current velocities.
    pressureScale_ = restarted_ && restart_.pressureScale > 0 ? restart_.pressureScale : characteristicPressure();
    chooseSoundSpeeds();
    models_.acousticDamping = models_.compressible && s_.schemes.acousticDamping > 0;
    if (models_.viscosity && s_.schemes.viscosityScheme == "implicit") {
        implicitViscosity_ = std::make_unique<ImplicitViscosity<D>>(s_.viscositySolution);
        models_.implicitViscosity = true;
        models_.pressurePredictor = s_.schemes.viscosityPressurePredictor;
    }
    if (!models_.pressurePredictor) {
        ps_.pressureAcceleration.clear();
    } else if (ps_.pressureAcceleration.size() != ps_.size()) {
        // A first start, or a restart from a file written without it: the first step is the plain splitting.
        if (restarted_)
            log::info("the start time's particles.vtu has no pressureAcceleration: the first step's implicit viscous "
                      "solve runs without the previous pressure (viscosity.pressurePredictor)");
        ps_.pressureAcceleration.assign(ps_.size(), Vec<D>::zero());
    }

    // The neighbour grid covers the box, its wall layers and one spacing of margin.
    Vec<D> lo, hi;
    for (int k = 0; k < D; ++k) {
        lo[k] = box_.lower[k] - (box_.wallLayers + 1) * l0;
        hi[k] = box_.upper[k] + (box_.wallLayers + 1) * l0;
    }
    double cell = std::max(c_.reG, c_.reL);
    if (models_.surfaceTension) cell = std::max({cell, surfaceParameters_.rs, surfaceParameters_.rFit});
    grid_ = std::make_unique<CellGrid<D>>(lo, hi, cell);
    // The outer list at the largest radius (the grid's cells), the inner at the smaller of the two kernel radii.
    listRadius_ = cell, listInnerRadius_ = std::min(c_.reG, c_.reL);
    // The neighbour lists hold about the lattice's neighbour counts within `cell` and the smaller kernel radius
    // (itself included) per particle, and are built through per-thread buffers of the same size: left out where
    // they would take over 1 GiB (about 0.6 million particles in 3D at 3.1 and 2.1 l0), where every pass searches
    // the cell list instead.
    {
        const double pi = 3.14159265358979;
        auto lattice = [&](double radius) {
            const double r = radius / l0;
            return D == 2 ? pi * r * r : 4.0 / 3.0 * pi * r * r * r;
        };
        // The PPE's (and the implicit viscous step's) matrix has Eigen's int indices: its nonzeros, about the
        // lattice's neighbours within reLaplacian per row (half again for compressed regions), must stay below 2^31.
        const double entries = 1.5 * (lattice(c_.reL) + 1) * double(ps_.size() - ps_.count(dummyKind));
        if (entries > double(std::numeric_limits<int>::max()))
            throw InputError("system/generateDict", "spacing", 0,
                             "the pressure equation's matrix would hold about " + formatNumber(entries) + " entries at "
                             "this spacing and reLaplacian " + formatNumber(s_.schemes.reLaplacian) + " (system/mpsSchemes), "
                             "over the 2^31 its 32-bit indices allow; take a coarser spacing or a smaller reLaplacian");
        const double perParticle = 1.2 * (lattice(listRadius_) + lattice(listInnerRadius_));
        useList_ = 2.0 * perParticle * double(ps_.size()) * sizeof(int) < double(1 << 30);
        if (!useList_)
            log::info("neighbour list: left out (it would take over 1 GiB at " + std::to_string(ps_.size()) +
                      " particles); every neighbour pass searches the cell list");
    }
    updateMaterial();
    models_.restPressure = models_.compressible && s_.schemes.compressibleRestState == "equilibrium";
    if (!models_.restPressure) {
        ps_.restPressure.clear();
    } else if (!restarted_) {  // a first start computes it, whatever the start file holds (gravity may have changed)
        computeRestPressure();
        writeStartState_ = true;
    } else if (ps_.restPressure.size() != ps_.size()) {
        throw InputError(timeName(time_) + "/particles.vtu", "restPressure", 0,
                             "point array is missing, but system/mpsSchemes has compressibility.restState: "
                             "equilibrium; restart from a time written with it, start from 0 "
                             "(startFrom: startTime), or set restState: lattice");
    }
    // pressure.initialGuess: extrapolated: CG starts from 2 x^n - x^(n-1) on the CPU (the device from x^n)
    extrapolatedGuess_ = s_.solution.initialGuess == "extrapolated" && s_.control.backend != "cuda";
    if (s_.solution.initialGuess == "extrapolated" && s_.control.backend == "cuda")
        log::info("mpsSolution pressure.initialGuess: extrapolated applies to the CPU backend; the device's CG starts "
                  "from the last pressure");
    if (!extrapolatedGuess_) ps_.ppeSolution.clear(), ps_.ppeSolutionBefore.clear();
    if (s_.control.backend == "cuda") {
        // The device solves every linear system with Jacobi-preconditioned CG (DeviceStep.cu), whatever
        // mpsSolution names: said once, so that iteration counts are not compared with the CPU's as like for like.
        const auto deviceSolver = [](const SolutionSettings& set, const std::string& block) {
            if (set.solver != "CG" || set.preconditioner != "diagonal")
                log::info("mpsSolution " + block + ": solver " + set.solver +
                          (set.solver == "CG" ? " with preconditioner " + set.preconditioner : std::string()) +
                          " applies to the CPU backend; the device runs CG with the diagonal (Jacobi) preconditioner");
        };
        deviceSolver(s_.solution, "pressure");
        if (models_.implicitViscosity) deviceSolver(s_.viscositySolution, "viscosity");
        device_ = std::make_unique<cuda::DeviceStep<D>>(deviceSetup(), ps_);
    }
}

// What the CUDA step needs from the case: the same constants and switches as the CPU step.
template <int D>
cuda::DeviceStepSetup<D> SemiImplicitSolver<D>::deviceSetup() const {
    cuda::DeviceStepSetup<D> d;
    d.c = c_, d.walls = walls_, d.gravity = gravity_;
    d.viscosity = models_.viscosity, d.implicitViscosity = models_.implicitViscosity;
    d.pressurePredictor = models_.pressurePredictor;
    d.viscousStressTranspose = models_.viscousStressTranspose;
    d.viscosityMean = models_.viscosityMean;
    d.densitySmoothing = models_.densitySmoothing, d.surfaceTension = models_.surfaceTension;
    d.localWallDensity = models_.localWallDensity;
    d.densityPartAwayFromSurface = models_.densityPartAwayFromSurface;
    d.laplaceJump = models_.laplaceJump;
    d.compressible = models_.compressible, d.freeSurface = models_.freeSurface;
    d.pressureGradient = models_.pressureGradient, d.collision = models_.collision;
    d.particleShifting = models_.particleShifting, d.shifting = shifting_;
    d.gamma = s_.schemes.gamma, d.densityRelaxationTime = s_.schemes.densityRelaxationTime;
    d.densitySelfWeight = s_.schemes.densitySelfWeight;
    d.mixedCompressibleTerm = s_.schemes.compressibleTerm == "mixed";
    d.wendlandSource = models_.wendlandSource;
    d.surfaceCriterion = surfaceCriterion_, d.collisionParameters = collision_;
    d.table = surfaceTension_, d.surface = surfaceParameters_;
    for (const Phase& ph : s_.physics.phases) {
        d.phaseRho.push_back(ph.rho), d.phaseMu.push_back(ph.mu);
        if (ph.rho > d.wallRho) d.wallRho = ph.rho, d.wallMu = ph.mu;  // as updateMaterial()
    }
    d.soundSpeed = soundSpeed_;
    d.acousticDamping = models_.acousticDamping, d.dampingTime = dampingTime_;
    const CellGridView<D>& g = grid_->view();
    d.gridLower = g.origin, d.cellSize = g.cellSize;
    for (int k = 0; k < D; ++k) d.gridUpper[k] = box_.upper[k] + (box_.wallLayers + 1) * c_.l0;
    d.ppe = s_.solution, d.viscous = s_.viscositySolution;
    return d;
}

// The device's particles and step fields on the host, and the host grid on their positions.
template <int D>
void SemiImplicitSolver<D>::syncFromDevice() {
    if (!device_ || hostCurrent_) return;
    device_->download(ps_, &n_, &rho_, models_.surfaceTension ? &curvature_.kappa : nullptr,
                      models_.freeSurface ? &inSystem_ : nullptr);
    if (models_.freeSurface) {  // the free surface is what carries pressure but has no PPE row (as on the CPU)
        surface_.assign(ps_.size(), 0);
        for (std::size_t i = 0; i < ps_.size() && i < inSystem_.size(); ++i)
            surface_[i] = carriesPressure(ps_.kind[i]) && !inSystem_[i];
    }
    grid_->build(ps_.position);
    hostCurrent_ = true;
}

template <int D>
void SemiImplicitSolver<D>::updateMaterial() {
    const std::size_t n = ps_.size();
    phaseRho_.resize(n), mu_.resize(n);
    double rhoWall = 0, muWall = 0;
    for (const Phase& ph : s_.physics.phases)
        if (ph.rho > rhoWall) rhoWall = ph.rho, muWall = ph.mu;
    for (std::size_t i = 0; i < n; ++i) {
        if (ps_.kind[i] == fluidKind) {
            const Phase& ph = s_.physics.phases[ps_.phase[i]];
            phaseRho_[i] = ph.rho, mu_[i] = ph.mu;
        } else {
            phaseRho_[i] = rhoWall, mu_[i] = muWall;
        }
    }
    rho_ = phaseRho_;
}

// The densities of Eqs. (12)-(13) on the positions of the step's start: Eq. (3) for the fluid (densitySmoothing),
// the fluid beside them for the walls (wallDensity: local), each where its model runs.
template <int D>
void SemiImplicitSolver<D>::updateDensity() {
    const int n = int(ps_.size());
    smoothedRho_.resize(n);  // kept between steps: no allocation per step
    double* smoothed = smoothedRho_.data();
    const ParticleView<D> v = view(ps_.velocity);
    const double re = c_.reG, selfWeight = s_.schemes.densitySelfWeight * c_.n0G;
    const double* phaseRho = phaseRho_.data();
    const bool smoothFluid = models_.densitySmoothing, localWalls = models_.localWallDensity;
    cpu::forEachParticle(n, [&](int i) {
        smoothed[i] = particleDensity(i, v, phaseRho, re, selfWeight, smoothFluid, localWalls);
    });
    rho_.swap(smoothedRho_);
}

// Sound speeds of the compressible phases (Eq. 11): given in mpsSchemes, or from the rule
// C_s = sqrt(dP / (rho densityVariation)), with dP the scene's pressure scale
// max(rho_max |g| L, (D-1) sigma_max / (0.1 L), rho_max |u0|^2), L the largest extent of the box:
// a pressure change of dP then changes the phase's density by densityVariation.
// The pressure scale of the scene: hydrostatic over the domain, capillary at a tenth of it, or dynamic.
template <int D>
double SemiImplicitSolver<D>::characteristicPressure() const {
    double L = 0, rhoMax = 0, sigmaMax = 0, u2 = 0;
    for (int k = 0; k < D; ++k) L = std::max(L, box_.upper[k] - box_.lower[k]);
    for (const Phase& ph : s_.physics.phases) rhoMax = std::max(rhoMax, ph.rho);
    for (const SurfaceTensionPair& st : s_.physics.surfaceTension) sigmaMax = std::max(sigmaMax, st.sigma);
    for (std::size_t i = 0; i < ps_.size(); ++i) u2 = std::max(u2, norm2(ps_.velocity[i]));
    return std::max({rhoMax * std::sqrt(norm2(gravity_)) * L, (D - 1) * sigmaMax / (0.1 * L), rhoMax * u2});
}

template <int D>
void SemiImplicitSolver<D>::chooseSoundSpeeds() {
    const auto& phases = s_.physics.phases;
    soundSpeed_.assign(phases.size(), 0.0);
    dampingTime_.assign(phases.size(), 0.0);
    if (!models_.compressible) return;
    const double dP = pressureScale_;
    for (std::size_t k = 0; k < phases.size(); ++k) {
        if (!phases[k].compressible) continue;
        double cs = dP > 0 ? std::sqrt(dP / (phases[k].rho * s_.schemes.densityVariation)) : 0;
        bool given = false;
        for (const auto& [name, value] : s_.schemes.soundSpeed)
            if (name == phases[k].name) cs = value, given = true;
        if (!(cs > 0))
            throw InputError("system/mpsSchemes", "compressibility.soundSpeed." + phases[k].name, 0,
                             "the scene has no gravity, surface tension or initial velocity to set a sound speed from; "
                             "give one for this compressible phase");
        soundSpeed_[k] = cs;
        if (s_.schemes.acousticDamping > 0) {
            // zeta = 2 xi rho C_s L / pi damps the box's lowest acoustic mode (k = pi/L) with ratio xi: zeta/(rho C_s^2)
            double extent = 0;
            for (int a = 0; a < D; ++a) extent = std::max(extent, box_.upper[a] - box_.lower[a]);
            dampingTime_[k] = 2.0 * s_.schemes.acousticDamping * extent / (M_PI * cs);
        }
        char buf[200];
        std::snprintf(buf, sizeof buf, "phase %s is compressible (Eq. 11) with sound speed %.4g m/s%s", phases[k].name.c_str(), cs,
                      given ? " (mpsSchemes)" : " (rule: dP / (rho densityVariation))");
        log::info(buf);
        if (dampingTime_[k] > 0) {
            std::snprintf(buf, sizeof buf, "phase %s: acoustic damping ratio %g (bulk viscosity %.4g Pa s, relaxation time %.3g s)",
                          phases[k].name.c_str(), s_.schemes.acousticDamping,
                          dampingTime_[k] * phases[k].rho * cs * cs, dampingTime_[k]);
            log::info(buf);
        }
    }
}

// Eq. (12) as this step evaluates it: the scheme of mpsSchemes pressureGradient, with the step's curvature as the
// Laplace jump where surfaceTension.model is pressureJump.
template <int D>
PressureGradientScheme SemiImplicitSolver<D>::gradientScheme() const {
    PressureGradientScheme pg = models_.pressureGradient;
    if (models_.laplaceJump) pg.jump.kappa = curvature_.kappa.data(), pg.jump.table = surfaceTension_;
    return pg;
}

// The compressible term of Eq. (11) in the mixed source. The divergence part, (1 - gamma) div u/dt, has for a
// compressible phase div u^{n+1} = -(P^{n+1} - P^n)/(rho C_s^2 dt); the density part, gamma (n - n0)/(n0 dt^2),
// has the target n0 (1 + P^{n+1}/(rho C_s^2)). Together: (P^{n+1} - (1 - gamma) P^n)/(rho C_s^2 dt^2). The
// paper's P^{n+1} alone is the gamma = 1 limit: with gamma = 0.01 a steady pressure P then compresses the phase
// to P/(gamma rho C_s^2), 100 times its equation of state (a bubble under 0.2 m of water: -15 % in 0.1 s).
// Returns the factor of P^n in a step of length dt: 1 - gamma for "mixed", 0 for "paper".
template <int D>
double SemiImplicitSolver<D>::compressibleMemory(double dt) const {
    return s_.schemes.compressibleTerm == "mixed" ? 1.0 - s_.schemes.gammaAt(dt) : 0.0;
}

// PPE, Eqs. (10), (11) and (13) on the particles of v (velocities u*): number density n*, free surface, source
// term, the compressible diagonal. For a compressible particle the source also carries
// (memory P^n_i + (1 - memory) P^rest_i) / (rho_i C_s^2 dt^2): the term of Eq. (11) on P - P^rest, so that a
// particle is unstressed at its rest pressure (0 unless compressibility.restState: equilibrium).
// Acoustic damping (compressibility.acousticDamping): a bulk viscosity zeta adds -zeta div u^{n+1} to the pressure
// that the gradient sees. With the compression rate of Eq. (11), div u^{n+1} = -(P^{n+1} - P^n)/(rho C_s^2 dt), the
// gradient's pressure is Q = (1 + beta) P^{n+1} - beta P^n, beta = zeta/(rho C_s^2 dt). The PPE is solved for Q:
// its compressible diagonal becomes diag/(1 + beta), its source diag/(1 + beta) ((1 + beta) memory - beta) P^n +
// diag (1 - memory) P^rest; relaxPressure() then recovers P^{n+1} = (Q + beta P^n)/(1 + beta). At rest Q = P.
template <int D>
void SemiImplicitSolver<D>::assemblePressureEquation(const ParticleView<D>& v, double dt, double gamma, double memory,
                                                     bool damping, bool laplaceJump) {
    const int n = int(ps_.size());
    n_.resize(n), neighbourCount_.resize(n), surface_.assign(n, 0), inSystem_.assign(n, 0), source_.assign(n, 0.0);
    const MpsConstants c = c_;
    const bool detect = models_.freeSurface;
    const FreeSurfaceCriterion fs = surfaceCriterion_;
    const LaplaceJump jump = laplaceJump ? gradientScheme().jump : LaplaceJump{};
    const bool wendland = models_.wendlandSource;
    cpu::forEachParticle(n, [&](int i) {
        const ContinuitySums sums = continuitySums(i, v, carriesPressure(v.kind[i]) ? v.velocity : nullptr, c, wendland);
        n_[i] = sums.n, neighbourCount_[i] = sums.count;
        if (!carriesPressure(v.kind[i])) return;
        surface_[i] = detect && isFreeSurface(sums.n, sums.count, c.n0G, c.neighboursG, fs);
        if (surface_[i]) return;
        inSystem_[i] = 1;
        source_[i] = mixedSource(sums, c, gamma, dt, wendland) + laplaceJumpSource(i, v, c, jump);
    });
    if (models_.densityPartAwayFromSurface && gamma > 0) {
        const char* in = inSystem_.data();
        cpu::forEachParticle(n, [&](int i) {  // freeSurface.densityPart: no density part beside the surface
            if (in[i] && besideFreeSurface(i, v, in, c.reG))
                source_[i] -= densitySourcePart(continuitySums(i, v, v.velocity, c, wendland), c, gamma, dt, wendland);
        });
    }
    const double* diagonal = nullptr;
    if (models_.compressible) {
        // Eq. (11) divided by rho_i like Eq. (13): the term P_i / (rho_i C_s^2 dt^2) moves to the diagonal.
        compressibleDiagonal_.resize(n);
        double* diag = compressibleDiagonal_.data();
        const double* cs = soundSpeed_.data();
        const double* rho = rho_.data();
        const double* pn = ps_.pressure.data();
        const double* rest = ps_.restPressure.size() == std::size_t(n) ? ps_.restPressure.data() : nullptr;
        const double* tb = dampingTime_.data();
        cpu::forEachParticle(n, [&](int i) {
            const double ci = v.kind[i] == fluidKind ? cs[v.phase[i]] : 0.0;
            const double d = ci > 0 ? 1.0 / (rho[i] * ci * ci * dt * dt) : 0.0;
            const double beta = damping && ci > 0 ? tb[v.phase[i]] / dt : 0.0;
            diag[i] = d / (1.0 + beta);
            if (inSystem_[i])
                source_[i] += diag[i] * ((1.0 + beta) * memory - beta) * pn[i] + (rest ? d * (1.0 - memory) * rest[i] : 0.0);
        });
        diagonal = compressibleDiagonal_.data();
    }
    ppe_.assemble(v, c, inSystem_, source_, diagonal);
}

// Acoustic damping: P^{n+1} = (Q + beta P^n)/(1 + beta) on compressible particles, once the gradient has used Q
// (assemblePressureEquation).
template <int D>
void SemiImplicitSolver<D>::relaxPressure(double dt) {
    const int n = int(ps_.size());
    const double* tb = dampingTime_.data();
    cpu::forEachParticle(n, [&](int i) {
        // free-surface particles keep their p = 0 (they are not in the PPE, whose Q they would mix with P^n)
        if (ps_.kind[i] != fluidKind || !inSystem_[i] || !(soundSpeed_[ps_.phase[i]] > 0)) return;
        const double beta = tb[ps_.phase[i]] / dt;
        ps_.pressure[i] = (ps_.pressure[i] + beta * previousPressure_[i]) / (1.0 + beta);
    });
}

// compressibility.restState: equilibrium. The pressure that holds the initial particles at rest against gravity
// and surface tension, a = g + F^S/rho (Eq. 14): the pressure gradient of Eq. (12) should cancel a. Each pass
// projects the residual acceleration r = a - (1/rho) grad P with the PPE of the step (Eqs. 10, 13; u* = r tau,
// gamma = 0), A dP = -div r, and adds dP: the first pass is the PPE of a first step from rest; the next ones make up
// what the PPE's wall rows and the gradient of Eq. (12) do not share (the first pass leaves a hydrostatic column
// 13 % short at l0 = H/50; 20 passes bring it within 0.2 %). Passes stop when |r| stops falling by 2 %. For a closed box the system is singular (the
// pressure level); the compressible diagonal with tau = 10 L / C_min pins the level at 1e-3 of the box's lowest
// Laplacian mode. Each compressible particle keeps P as its rest pressure; it is also the starting pressure.
template <int D>
void SemiImplicitSolver<D>::computeRestPressure() {
    const int n = int(ps_.size());
    buildGrid("at the start");
    if (models_.densitySmoothing || models_.localWallDensity) updateDensity();
    double extent = 0, cmin = 0;
    for (int k = 0; k < D; ++k) extent = std::max(extent, box_.upper[k] - box_.lower[k]);
    for (double cs : soundSpeed_)
        if (cs > 0) cmin = cmin > 0 ? std::min(cmin, cs) : cs;
    const double tau = 10.0 * extent / cmin;
    std::vector<Vec<D>> zero(std::size_t(n), Vec<D>::zero()), body(std::size_t(n), Vec<D>::zero());
    {
        const ParticleView<D> v = view(zero);
        if (models_.surfaceTension)
            computeCurvature(v, surfaceTension_, surfaceParameters_, curvature_,
                             [](int count, auto&& f) { cpu::forEachParticle(count, f); });
        const double* curvature = curvature_.kappa.data();
        const char* transition = curvature_.transition.data();
        const double* phaseRho = phaseRho_.data();
        const bool surfaceForce = models_.surfaceTension && !models_.laplaceJump;  // else the jump of Eq. (12) holds it
        const Vec<D> g = gravity_;
        cpu::forEachParticle(n, [&](int i) {
            if (v.kind[i] != fluidKind) return;
            Vec<D> a = g;
            if (surfaceForce && transition[i])
                a += surfaceTensionAcceleration(i, v, phaseRho, curvature[i], surfaceTension_, surfaceParameters_);
            body[i] = a;
        });
    }
    ps_.restPressure.clear();
    ps_.pressure.assign(std::size_t(n), 0.0);
    std::vector<double> dp(static_cast<std::size_t>(n), 0.0), best;
    uStar_.assign(std::size_t(n), Vec<D>::zero());
    double previous = 0, first = 0, firstLevel = 0;
    int pass = 0, iterations = 0, kept = 0;  // kept: the solves whose sum is the field kept
    auto fluidMean = [&] {
        double sum = 0;
        long count = 0;
        for (int i = 0; i < n; ++i)
            if (ps_.kind[i] == fluidKind) sum += ps_.pressure[i], ++count;
        return sum / double(std::max(1L, count));
    };
    const int maxPasses = 20;
    for (; pass <= maxPasses; ++pass) {
        const ParticleView<D> v = view(zero);
        const MpsConstants c = c_;
        const PressureGradientScheme pg = gradientScheme();
        cpu::forEachParticle(n, [&](int i) {
            uStar_[i] = v.kind[i] == fluidKind ? (body[i] + pressureAcceleration(i, v, c, pg)) * tau : Vec<D>::zero();
        });
        double r2 = 0;
        int fluid = 0;
        for (int i = 0; i < n; ++i)
            if (ps_.kind[i] == fluidKind) r2 += norm2(uStar_[i]), ++fluid;
        const double r = std::sqrt(r2 / std::max(1, fluid)) / tau;  // rms residual acceleration
        if (pass == 0) first = r;
        if (pass > 0 && !(r < 0.98 * previous)) {  // no longer falling: keep the best field
            if (r > previous) ps_.pressure = best, kept = pass - 1;
            else previous = r, kept = pass;
            break;
        }
        previous = r, kept = pass;
        best = ps_.pressure;
        if (pass == maxPasses) break;
        assemblePressureEquation(view(uStar_), tau, 0.0, 0.0, false, false);  // dP: the jump is in P already
        dp.assign(std::size_t(n), 0.0);
        const PpeResult res = ppe_.solve(dp);
        iterations += res.iterations;
        if (!res.converged || !std::isfinite(res.residual))
            throw SolverError("the rest-pressure solve (compressibility.restState: equilibrium in system/mpsSchemes) "
                              "did not converge: residual " + std::to_string(res.residual) + " after " +
                              std::to_string(res.iterations) + " iterations; raise maxIter in system/mpsSolution "
                              "or set restState: lattice");
        for (int i = 0; i < n; ++i) ps_.pressure[i] += dp[i];
        if (pass == 0) firstLevel = fluidMean();
    }
    // In a closed box the level is free (a constant leaves Eqs. 11-13 unchanged, walls being incompressible) and
    // drifts over the passes: keep that of the first pass, the PPE of a first step from rest.
    if (!models_.freeSurface) {
        const double shift = firstLevel - fluidMean();
        for (int i = 0; i < n; ++i)
            if (carriesPressure(ps_.kind[i])) ps_.pressure[i] += shift;
    }
    ps_.restPressure.assign(std::size_t(n), 0.0);
    double lo = 0, hi = 0;
    bool any = false;
    for (int i = 0; i < n; ++i) {
        if (ps_.kind[i] != fluidKind || !(soundSpeed_[ps_.phase[i]] > 0)) continue;
        ps_.restPressure[i] = ps_.pressure[i];
        lo = any ? std::min(lo, ps_.pressure[i]) : ps_.pressure[i];
        hi = any ? std::max(hi, ps_.pressure[i]) : ps_.pressure[i];
        any = true;
    }
    char buf[320];
    std::snprintf(buf, sizeof buf, "rest pressure of the compressible phases (restState: equilibrium): %.6g to %.6g Pa; "
                  "%d passes, %d PPE iterations; rms residual acceleration %.3g m/s^2 (%.3g with no pressure)",
                  lo, hi, kept, iterations, previous, first);
    log::info(buf);
    if (kept == 0)  // e.g. a layer of gas over a liquid at density ratio 1000: the first solve raised the gas's residual
        log::warning("the rest-pressure iteration (compressibility.restState: equilibrium in system/mpsSchemes) did not "
                     "lower the rms residual acceleration in its first pass, so the rest pressure is uniform, not in "
                     "equilibrium with gravity and surface tension, as with restState: lattice (set it to make that the "
                     "case's stated choice)");
}

template <int D>
ParticleView<D> SemiImplicitSolver<D>::view(const std::vector<Vec<D>>& velocity) const {
    ParticleView<D> v;
    v.n = int(ps_.size());
    v.position = ps_.position.data();
    v.velocity = velocity.data();
    v.pressure = ps_.pressure.data();
    v.kind = ps_.kind.data();
    v.phase = ps_.phase.data();
    v.rho = rho_.data();
    v.mu = mu_.data();
    v.grid = grid_->view();
    if (listCurrent_) v.list = list_.view();
    return v;
}

template <int D>
std::string SemiImplicitSolver<D>::particleDescription(int i) const {
    char buf[256];
    std::string pos;
    for (int k = 0; k < D; ++k) pos += (k ? ", " : "") + std::to_string(ps_.position[i][k]);
    std::snprintf(buf, sizeof buf, "particle id %lld (kind %d, phase %d) at (%s)", (long long)ps_.id[i], ps_.kind[i],
                  ps_.phase[i], pos.c_str());
    return buf;
}

// What to change when a step goes wrong: the limit that set the time step from the last good state (not the last
// step's: a blow-up's own speed makes that the Courant limit), and deltaT.
template <int D>
std::string SemiImplicitSolver<D>::stepAdvice() const {
    std::string advice = limitAdvice();
    // Viscosity damps a capillary wave of a few l0 at the rate nu (pi/l0)^2, which falls short of its frequency where
    // the particle-scale Ohnesorge number is small: a drop of mu = 0.01 (Oh 0.07 at l0 = 0.02) then gains more kinetic
    // energy than its shape holds, at any deltaT, and stays bounded with both settings named here (README).
    // Each setting is named only where the case does not have it already.
    const bool dampingMissing = models_.compressible && s_.schemes.acousticDamping < 1;
    if (capillaryTimeStep_ > 0 && (s_.control.maxCapillary > 0.25 || dampingMissing)) {
        char oh[32];
        std::snprintf(oh, sizeof oh, "%.3g", capillaryOhnesorge_);
        std::string set;
        if (s_.control.maxCapillary > 0.25) set = "maxCapillary 0.25 in system/controlDict";
        if (dampingMissing) set += std::string(set.empty() ? "" : " and ") + "compressibility.acousticDamping 1 in system/mpsSchemes";
        advice += std::string("; with surface tension where the particle-scale Ohnesorge number mu / sqrt(rho sigma l0) "
                              "is small (here ") + oh + "), set " + set + ", which a smaller deltaT does not replace";
    }
    return advice;
}

template <int D>
std::string SemiImplicitSolver<D>::limitAdvice() const {
    const std::string key = goodDtLimit_;
    if (key == "deltaT") {
        // A deltaT far below the gravity step (g dt^2 / 2 = maxCourant l0) is no stability limit any more: there a
        // smaller one is the likelier cause (damBreak2D at a/20 diverged in its first step at deltaT 1e-9).
        const double gravityStep = gravityTimeStep();
        const bool densityPart = s_.schemes.gamma > 0 || s_.schemes.densityRelaxationTime > 0;
        if (densityPart && gravityStep > 0 && s_.control.deltaT < 0.01 * gravityStep) {
            char buf[160];
            std::snprintf(buf, sizeof buf, "deltaT (%.3g s) is already %.3g times below the gravity step sqrt(2 maxCourant "
                          "l0 / g) = %.3g s, so a smaller one will not help: ", s_.control.deltaT,
                          gravityStep / s_.control.deltaT, gravityStep);
            return std::string(buf) + "the number-density part of the PPE source, which acts once per step, is the "
                   "likelier cause; take a larger deltaT in system/controlDict, or lower gamma or lengthen "
                   "densityRelaxationTime in system/mpsSchemes";
        }
        std::string advice = "reduce deltaT in system/controlDict (it set the time step from the last good state)";
        // Below the stability limits a smaller step is not always calmer: the number-density part of Eq. (10)
        // acts once per step, and a still tank moves more as dt shrinks (doc/validation.md, "The time step").
        if (densityPart)
            advice += "; if a smaller deltaT makes it worse, the number-density part of the PPE source is the likelier "
                      "cause: lower gamma or lengthen densityRelaxationTime in system/mpsSchemes";
        return advice;
    }
    const char* why = key == "maxCourant"    ? "the Courant limit"
                      : key == "maxDiffusion" ? "the explicit viscous limit"
                                              : "the capillary limit";
    return "reduce " + key + " or deltaT in system/controlDict (" + why + ", " + key + ", set the time step from the "
           "last good state)";
}

template <int D>
void SemiImplicitSolver<D>::buildNeighbourList() {
    if (!useList_) return;
    list_.build(grid_->view(), ps_.position.data(), int(ps_.size()), listRadius_, listInnerRadius_, ps_.kind.data(),
                dummyKind);
    listCurrent_ = true;
}

template <int D>
void SemiImplicitSolver<D>::buildGrid(const char* stage) {
    listCurrent_ = false;
    const int outside = grid_->build(ps_.position);
    if (outside >= 0)
        throw SolverError(particleDescription(outside) + " left the domain and its walls (" + stage +
                          "); " + stepAdvice());
}

// A particle at rest accelerated by g moves g dt^2 / 2: the step that keeps that at maxCourant l0 (0 without gravity).
template <int D>
double SemiImplicitSolver<D>::gravityTimeStep() const {
    const double g = norm(gravity_);
    return g > 0 ? std::sqrt(2.0 * s_.control.maxCourant * c_.l0 / g) : 0.0;
}

template <int D>
double SemiImplicitSolver<D>::stableTimeStep(std::string& limitKey) const {
    const int n = int(ps_.size());
    const double umax = device_ ? device_->maxSpeed() : std::sqrt(cpu::maxOver(n, [&](int i) { return norm2(ps_.velocity[i]); }));
    const double l0 = c_.l0;
    double dt = s_.control.deltaT;
    limitKey = "deltaT";
    auto limit = [&](double candidate, const char* key) {
        if (candidate < dt) dt = candidate, limitKey = key;
    };
    if (umax > 0) limit(s_.control.maxCourant * l0 / umax, "maxCourant");
    if (models_.viscosity && !implicitViscosity_ && maxKinematicViscosity_ > 0)
        limit(s_.control.maxDiffusion * l0 * l0 / maxKinematicViscosity_, "maxDiffusion");
    if (const double gravityStep = gravityTimeStep(); gravityStep > 0) limit(gravityStep, "maxCourant");
    if (capillaryTimeStep_ > 0) limit(s_.control.maxCapillary * capillaryTimeStep_, "maxCapillary");
    return dt;
}

template <int D>
void SemiImplicitSolver<D>::advance(double dt) {
    if (device_) return advanceOnDevice(dt);
    const auto t0 = Clock::now();
    const int n = int(ps_.size());
    {
        ScopedTimer t(timers_.neighbourSearch);
        const bool reorder = steps_ % 20 == 0;  // keep neighbours close in memory
        if (reorder) {
            buildGrid("before the step");
            ps_.reorder(grid_->cellOrder());
            updateMaterial();
        }
        // The last step's stability pass left the grid and the list at these positions (listCurrent_).
        if (reorder || !listCurrent_) {
            buildGrid("before the step");
            buildNeighbourList();
        }
    }
    uStar_.resize(n), uNew_.resize(n);
    if (implicitViscosity_) explicitAcceleration_.resize(n);
    if (models_.densitySmoothing || models_.localWallDensity) {
        ScopedTimer t(timers_.forces);
        updateDensity();
    }

    // Prediction, the explicit part of the momentum equation (Eq. 2; Eq. 1's continuity is the PPE's):
    // u* = u^n + dt (F^V/rho + g + F^S/rho); r* = r^n + dt u*. With implicit viscosity F^V is
    // taken at u* (ImplicitViscosity), the other accelerations explicitly.
    {
        ScopedTimer t(timers_.forces);
        const ParticleView<D> v = view(ps_.velocity);
        const bool implicit = implicitViscosity_ != nullptr;
        const bool viscosity = models_.viscosity && !implicit;
        const Vec<D> g = gravity_;
        const MpsConstants c = c_;
        const BoxWalls<D> walls = walls_;
        const ViscosityMean mean = models_.viscosityMean;
        const bool surfaceTension = models_.surfaceTension;
        if (surfaceTension)
            computeCurvature(v, surfaceTension_, surfaceParameters_, curvature_,
                             [](int count, auto&& f) { cpu::forEachParticle(count, f); });
        const double* curvature = curvature_.kappa.data();
        const char* transition = curvature_.transition.data();
        const double* phaseRho = phaseRho_.data();
        const SurfaceTensionTable& table = surfaceTension_;
        const SurfaceTensionParameters sp = surfaceParameters_;
        const bool surfaceForce = surfaceTension && !models_.laplaceJump;
        const Vec<D>* pressureShare = models_.pressurePredictor ? ps_.pressureAcceleration.data() : nullptr;
        const bool stressTranspose = models_.viscousStressTranspose;
        if (stressTranspose) {
            gradU_.resize(n);
            cpu::forEachParticle(n, [&](int i) {
                if (v.kind[i] == fluidKind) gradU_[i] = velocityGradient(i, v, c.reG, c.n0G);
            });
        }
        const VelocityGradient<D>* gradU = gradU_.data();
        cpu::forEachParticle(n, [&](int i) {
            if (v.kind[i] != fluidKind) { uStar_[i] = Vec<D>::zero(); return; }
            Vec<D> a = g;
            if (viscosity) a += viscousAcceleration(i, v, c, walls, mean);
            if (stressTranspose) a += viscousStressTransposeAcceleration(i, v, gradU, c.reG, c.n0G);
            if (surfaceForce && transition[i]) a += surfaceTensionAcceleration(i, v, phaseRho, curvature[i], table, sp);
            if (pressureShare) a += pressureShare[i];
            if (implicit) explicitAcceleration_[i] = a;
            else uStar_[i] = v.velocity[i] + a * dt;
        });
        if (implicit) {
            lastViscousSolve_ = implicitViscosity_->predict(v, c, walls, mean, dt, explicitAcceleration_, uStar_);
            checkViscousSolve();
        }
        // viscosity.pressurePredictor: the solve saw the velocity with the pressure's share; the projection below
        // takes the whole pressure again, so its share leaves u* here. What stays is the viscous smoothing of it.
        if (pressureShare)
            cpu::forEachParticle(n, [&](int i) {
                if (v.kind[i] == fluidKind) uStar_[i] -= pressureShare[i] * dt;
            });
        listCurrent_ = false;
        for (int i = 0; i < n; ++i)
            if (ps_.kind[i] == fluidKind) ps_.position[i] += uStar_[i] * dt;
    }
    {
        ScopedTimer t(timers_.neighbourSearch);
        buildGrid("after the prediction");
        buildNeighbourList();
    }

    {
        ScopedTimer t(timers_.ppeAssembly);
        assemblePressureEquation(view(uStar_), dt, s_.schemes.gammaAt(dt), compressibleMemory(dt), models_.acousticDamping,
                                 models_.laplaceJump);
    }
    {
        ScopedTimer t(timers_.ppeSolve);
        if (models_.acousticDamping) previousPressure_ = ps_.pressure;
        std::vector<double>& x = ps_.pressure;  // CG starts from it and leaves the solution in it
        if (extrapolatedGuess_) {
            // pressure.initialGuess: extrapolated: x^n + (x^n - x^(n-1)), the last two solutions (ParticleSet)
            std::vector<double>& now = ps_.ppeSolution;
            std::vector<double>& before = ps_.ppeSolutionBefore;
            if (now.size() == x.size() && before.size() == x.size())
                for (std::size_t i = 0; i < x.size(); ++i) x[i] = 2.0 * now[i] - before[i];
            else if (now.size() == x.size())
                x = now;
        }
        lastPpe_ = ppe_.solve(x);
        if (extrapolatedGuess_) ps_.ppeSolutionBefore.swap(ps_.ppeSolution), ps_.ppeSolution = x;
        checkPpeSolve();
    }

    // Correction, the pressure part of Eq. (2): u^{n+1} = u* - dt (1/rho) grad P (Eq. 12), collision (Eqs. 20-21),
    // r^{n+1} = r* + dt (u^{n+1} - u*).
    {
        ScopedTimer t(timers_.forces);
        {
            const ParticleView<D> v = view(uStar_);
            const MpsConstants c = c_;
            const PressureGradientScheme pg = gradientScheme();
            cpu::forEachParticle(n, [&](int i) {
                uNew_[i] = v.kind[i] == fluidKind ? uStar_[i] + pressureAcceleration(i, v, c, pg) * dt : Vec<D>::zero();
            });
        }
        if (models_.acousticDamping) relaxPressure(dt);
        if (models_.pressurePredictor)  // for the next step's viscous solve (collision is not a pressure force)
            cpu::forEachParticle(n, [&](int i) { ps_.pressureAcceleration[i] = (uNew_[i] - uStar_[i]) * (1.0 / dt); });
        if (models_.collision) {
            const ParticleView<D> v = view(uNew_);
            const CollisionParameters col = collision_;
            cpu::forEachParticle(n, [&](int i) {
                ps_.velocity[i] = v.kind[i] == fluidKind ? collisionVelocity(i, v, col) : Vec<D>::zero();
            });
        } else {
            ps_.velocity = uNew_;
        }
        listCurrent_ = false;  // r^{n+1}: the list of r* no longer holds every pair within its radius
        for (int i = 0; i < n; ++i)
            if (ps_.kind[i] == fluidKind) ps_.position[i] += (ps_.velocity[i] - uStar_[i]) * dt;
        // Particle shifting at r^{n+1}, on the cell list of r* (the particles moved by dt (u^{n+1} - u*) since).
        if (models_.particleShifting) {
            shift_.resize(n);
            const ParticleView<D> v = view(ps_.velocity);
            const ShiftingParameters sh = shifting_;
            const char* in = models_.freeSurface ? inSystem_.data() : nullptr;
            cpu::forEachParticle(n, [&](int i) {
                shift_[i] = v.kind[i] == fluidKind ? shiftDisplacement(i, v, sh, dt, in) : Vec<D>::zero();
            });
            for (int i = 0; i < n; ++i) ps_.position[i] += shift_[i];
        }
    }
    time_ += dt;
    ++steps_;
    checkState();
    timers_.total += seconds(t0, Clock::now());
}

template <int D>
void SemiImplicitSolver<D>::checkState() const {
    const int n = int(ps_.size());
    for (int i = 0; i < n; ++i) {
        bool finite = std::isfinite(ps_.pressure[i]);
        for (int k = 0; k < D; ++k) finite = finite && std::isfinite(ps_.position[i][k]) && std::isfinite(ps_.velocity[i][k]);
        if (!finite) nonFinite(i);
    }
}

template <int D>
void SemiImplicitSolver<D>::nonFinite(int i) const {
    throw SolverError("NaN or Inf at t = " + timeName(time_) + " in " + particleDescription(i) +
                      "; " + stepAdvice());
}

namespace {
// A warning that comes every step is shown this often, then only counted (the closing summary and stability.csv).
constexpr int repeatedWarnings = 10;
const char* const moreNotShown = " (shown 10 times; later ones are counted in the closing summary and "
                                 "postProcessing/stability.csv)";
} // namespace

// The step's linear solves (implicit viscosity where it runs, the PPE once solved): a residual above the
// right-hand side's norm (or NaN) is divergence, not slow convergence.
template <int D>
void SemiImplicitSolver<D>::checkViscousSolve() const {
    if (!(lastViscousSolve_.residual <= 1.0))
        throw SolverError("the implicit viscous step diverged at t = " + timeName(time_) + " (relative residual " +
                          std::to_string(lastViscousSolve_.residual) + "); reduce deltaT in system/controlDict");
    if (!lastViscousSolve_.converged && ++viscousWarnings_ <= repeatedWarnings)
        log::warning("implicit viscous step did not converge at t = " + timeName(time_) + ": residual " +
                     std::to_string(lastViscousSolve_.residual) + "; raise viscosity.maxIter in system/mpsSolution" +
                     (device_ ? std::string() : ", or try viscosity.solver: CHOLMOD") +
                     (viscousWarnings_ == repeatedWarnings ? moreNotShown : ""));
}

template <int D>
void SemiImplicitSolver<D>::checkPpeSolve() const {
    if (!(lastPpe_.residual <= 1.0))
        throw SolverError("the pressure Poisson equation diverged at t = " + timeName(time_) + " (relative residual " +
                          std::to_string(lastPpe_.residual) + " after " + std::to_string(lastPpe_.iterations) +
                          " iterations); " + stepAdvice() +
                          (device_ ? std::string() : ", or try solver: CHOLMOD in system/mpsSolution"));
    if (!lastPpe_.converged && ++ppeWarnings_ <= repeatedWarnings)
        log::warning("PPE did not converge at t = " + timeName(time_) + ": residual " + std::to_string(lastPpe_.residual) +
                     " after " + std::to_string(lastPpe_.iterations) + " iterations; raise maxIter or loosen tolerance in "
                     "system/mpsSolution" + (ppeWarnings_ == repeatedWarnings ? moreNotShown : ""));
}

// The CUDA step: the device runs the passes, the host the same checks as for the CPU step.
template <int D>
void SemiImplicitSolver<D>::advanceOnDevice(double dt) {
    const auto t0 = Clock::now();
    hostCurrent_ = false;  // from the step's first pass on, the device holds the state, even if the step fails
    cuda::DeviceStepReport r;
    try {
        r = device_->advance(dt, steps_ % 20 == 0);
    } catch (const SolverError&) {
        throw;
    } catch (const std::exception& e) {  // Thrust's system_error, bad_alloc of a grown matrix
        throw SolverError(std::string("the CUDA step failed at t = ") + timeName(time_) + ": " + e.what() +
                          "; run the case with backend: cpu in system/controlDict");
    }
    timers_.neighbourSearch += r.neighbourSearch, timers_.forces += r.forces;
    timers_.ppeAssembly += r.ppeAssembly, timers_.ppeSolve += r.ppeSolve;
    if (r.outside >= 0) {
        syncFromDevice();
        throw SolverError(particleDescription(r.outside) + " left the domain and its walls (" + r.stage +
                          "); " + stepAdvice());
    }
    lastViscousSolve_ = {r.viscous.iterations, r.viscous.residual, r.viscous.converged};
    lastPpe_ = {r.unknowns, r.ppe.iterations, r.ppe.residual, r.ppe.converged};
    if (!(lastPpe_.residual <= 1.0) || !(lastViscousSolve_.residual <= 1.0)) syncFromDevice();
    if (models_.implicitViscosity) checkViscousSolve();
    if (r.viscous.residual <= 1.0) checkPpeSolve();  // after a diverged viscous step the PPE did not run
    time_ += dt;
    ++steps_;
    if (r.nonFinite >= 0) {
        syncFromDevice();
        nonFinite(r.nonFinite);
    }
    timers_.total += seconds(t0, Clock::now());
}

// A time directory: the run state first (uniform/time), then particles.vtu, whose rename completes it.
template <int D>
RunState SemiImplicitSolver<D>::runState(double time, long step) const {
    RunState state;
    state.time = time, state.step = step, state.pressureScale = pressureScale_;
    state.nextWrite = nextWrite_, state.writeInterval = s_.control.writeInterval;
    if (monitor_) state.initialPhaseVolume = monitor_->initialVolumes();
    for (const auto& f : functions_) state.functions.push_back(f.state());
    return state;
}

// A time directory's two files, so that they are of one state even where the directory held an earlier run's: the
// particles (the long write) to particles.vtu.new first, then uniform/time, then the rename that completes the
// directory (a run killed before it leaves the directory without particles.vtu, which a restart skips).
template <int D>
template <class WriteParticles>
void SemiImplicitSolver<D>::commitTimeDirectory(const std::string& dir, const RunState& state, WriteParticles&& write) const {
    const fs::path staged = fs::path(dir) / "particles.vtu.new", file = fs::path(dir) / "particles.vtu";
    write(staged.string());
    std::error_code ec;
    fs::remove(file, ec);  // an earlier run's: from here the directory is incomplete until the rename
    writeRunState(dir, state);
    fs::rename(staged, file, ec);
    if (ec) throw SolverError("cannot move '" + staged.string() + "' to '" + file.string() + "': " + ec.message());
}

// The last good state after a failure: particles and run state only.
template <int D>
void SemiImplicitSolver<D>::writeState(const std::string& dir, const ParticleSet<D>& ps, const RunState& state) const {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw SolverError("cannot create '" + dir + "': " + ec.message() + "; earlier results are intact");
    commitTimeDirectory(dir, state, [&](const std::string& file) { writeParticles<D>(file, ps, state.time); });
}

template <int D>
ExtraFields SemiImplicitSolver<D>::stepFields(std::vector<double>& surface) const {
    surface.assign(ps_.size(), 0.0);
    for (std::size_t i = 0; i < surface_.size() && i < ps_.size(); ++i) surface[i] = surface_[i];
    ExtraFields extra;
    if (n_.size() == ps_.size()) extra["numberDensity"] = &n_;
    if (surface_.size() == ps_.size() && models_.freeSurface) extra["freeSurface"] = &surface;
    bool densityRequested = false;
    for (const std::string& f : s_.control.writeFields) densityRequested = densityRequested || f == "density";
    if ((models_.densitySmoothing || densityRequested) && rho_.size() == ps_.size()) extra["density"] = &rho_;
    if (models_.surfaceTension && curvature_.kappa.size() == ps_.size()) extra["curvature"] = &curvature_.kappa;
    return extra;
}

template <int D>
void SemiImplicitSolver<D>::write() const {
    ScopedTimer t(timers_.output);
    const fs::path dir = fs::path(s_.caseDir) / timeName(time_);
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw SolverError("cannot create '" + dir.string() + "': " + ec.message() + "; earlier results are intact");
    std::vector<double> surface;
    ExtraFields extra = stepFields(surface);
    std::vector<std::vector<double>> vorticity;
    for (const std::string& f : s_.control.writeFields)
        if (f == "vorticity") {
            // The grid holds the current positions: monitorStability rebuilt it after the step.
            const ParticleView<D> v = view(ps_.velocity);
            const int n = int(ps_.size());
            const int components = D == 2 ? 1 : 3;
            vorticity.assign(components, std::vector<double>(n, 0.0));
            const double re = c_.reG, n0 = c_.n0G;
            cpu::forEachParticle(n, [&](int i) {
                if (v.kind[i] != fluidKind) return;
                const Vec<3> w = curl(i, v, v.velocity, re, n0, [&](int j) { return v.kind[j] != dummyKind; });
                for (int k = 0; k < components; ++k) vorticity[k][i] = w[D == 2 ? 2 : k];
            });
            if (D == 2) extra["vorticity"] = &vorticity[0];
            else extra["vorticityX"] = &vorticity[0], extra["vorticityY"] = &vorticity[1], extra["vorticityZ"] = &vorticity[2];
        }
    commitTimeDirectory(dir.string(), runState(time_, steps_),
                        [&](const std::string& file) { writeParticles<D>(file, ps_, time_, extra); });
    writePvd(s_.caseDir);
}

// The step's stability record (StabilityMonitor): distances and stranded particles over the neighbours within
// the gradient radius, phase volumes from the number density n* of the step (particleVolume).
template <int D>
void SemiImplicitSolver<D>::monitorStability(double dt) {
    if (!device_) {  // for this pass and the next step's first passes, at the same positions
        ScopedTimer t(timers_.neighbourSearch);
        buildGrid("after the step");
        buildNeighbourList();
    }
    ScopedTimer t(timers_.output);
    StabilityRecord r;
    r.time = time_, r.dt = dt, r.step = steps_;
    r.ppeIterations = lastPpe_.iterations, r.ppeResidual = lastPpe_.residual, r.ppeConverged = lastPpe_.converged;
    if (device_) {
        cuda::DeviceStability st = device_->stability();
        if (st.outside >= 0) {
            syncFromDevice();
            throw SolverError(particleDescription(st.outside) + " left the domain and its walls (after the step); " +
                              stepAdvice());
        }
        r.maxSpeed = st.maxSpeed, r.minDistance = st.minDistance / c_.l0, r.stranded = st.stranded;
        r.phaseVolume = st.phaseVolume;
        monitor_->record(r);
        checkSpeed(r.maxSpeed);
        return;
    }
    const int n = int(ps_.size());
    const ParticleView<D> v = view(ps_.velocity);
    const double re = c_.reG;
    double minDistance = 1e300, u2 = 0;
    int stranded = 0;
    // Each fluid particle's volume (monitoredVolume), from the same neighbour pass; summed per phase in order below.
    const bool volumes = int(n_.size()) >= n && int(inSystem_.size()) >= n;
    const char* in = inSystem_.data();
    const bool freeSurface = models_.freeSurface;
    const double cell = std::pow(c_.l0, D);
    std::vector<double> volume(volumes ? std::size_t(n) : 0, 0.0);
#pragma omp parallel for schedule(static) reduction(min : minDistance) reduction(max : u2) reduction(+ : stranded)
    for (int i = 0; i < n; ++i) {
        if (v.kind[i] != fluidKind) continue;
        u2 = std::max(u2, norm2(ps_.velocity[i]));
        int same = 0, other = 0;
        bool cut = false;  // a neighbour out of the PPE: the free surface cuts i's support (besideFreeSurface)
        v.forEachNeighbour(i, re, [&](int j, const Vec<D>&, double r) {
            if (volumes && freeSurface) cut = cut || outOfPressureSystem(j, v, in);
            if (j == i) return;
            minDistance = std::min(minDistance, r);
            if (v.kind[j] == fluidKind) (v.phase[j] == v.phase[i] ? same : other)++;
        });
        stranded += (same == 0 && other > 0);
        if (volumes) volume[i] = particleVolume(cell, c_.n0G, n_[i], freeSurface && cut);
    }
    r.maxSpeed = std::sqrt(u2);
    if (monitor_->speedBound() > 0 && r.maxSpeed > monitor_->speedBound()) {  // rare: which phase it is, for the notes
        // (within a rounding of the reduction's value: a scalar loop need not round norm2 as the vectorised one)
        for (int i = 0; i < n; ++i)
            if (ps_.kind[i] == fluidKind && norm2(ps_.velocity[i]) >= u2 * (1 - 1e-12)) {
                r.maxSpeedPhase = ps_.phase[i];
                break;
            }
    }
    r.minDistance = minDistance < 1e300 ? minDistance / c_.l0 : 0.0;
    r.stranded = stranded;
    r.phaseVolume.assign(s_.physics.phases.size(), 0.0);
    for (int i = 0; i < n && volumes; ++i)
        if (ps_.kind[i] == fluidKind) r.phaseVolume[ps_.phase[i]] += volume[i];
    monitor_->record(r);
    checkSpeed(r.maxSpeed);
}

// Function objects whose time has come (the start time included); their cost counts as output.
template <int D>
void SemiImplicitSolver<D>::executeFunctions(bool writeTime) {
    ScopedTimer t(timers_.output);
    for (auto& f : functions_)
        if (time_ >= f.nextTime() - 1e-9 * s_.control.writeInterval) {
            syncFromDevice();
            f.execute(ps_, time_, writeTime);
        }
}

// The divergence guard on speed: far past what the scene's pressure scale can produce is a blow-up.
template <int D>
void SemiImplicitSolver<D>::checkSpeed(double maxSpeed) {
    const double bound = monitor_->speedBound(), ratio = s_.control.maxSpeedRatio;
    if (!(ratio > 0 && bound > 0 && maxSpeed > ratio * bound)) return;
    syncFromDevice();
    int worst = 0;
    for (int i = 1; i < int(ps_.size()); ++i)
        if (norm2(ps_.velocity[i]) > norm2(ps_.velocity[worst])) worst = i;
    char buf[200];
    std::snprintf(buf, sizeof buf, "speed %.4g m/s at t = %s is %.3g times the physical bound %.4g m/s in ", maxSpeed,
                  timeName(time_).c_str(), maxSpeed / bound, bound);
    throw SolverError(buf + particleDescription(worst) +
                      "; the run is diverging: " + stepAdvice() + " (maxSpeedRatio sets this guard)");
}

// runTimeModifiable: a changed controlDict takes effect at the next step; a bad edit is reported and ignored.
template <int D>
bool SemiImplicitSolver<D>::rereadControlDict() {
    const fs::path file = fs::path(s_.caseDir) / "system" / "controlDict";
    std::error_code ec;
    const auto stamp = fs::last_write_time(file, ec);
    if (ec || stamp == controlDictStamp_) return false;
    controlDictStamp_ = stamp;
    ControlSettings c;
    try {
        c = readControlDict(s_.caseDir);
    } catch (const InputError& e) {
        log::warning(std::string("system/controlDict changed but is not valid, so the run goes on with the settings it had: ") +
                     e.what());
        return false;
    }
    ControlSettings& now = s_.control;
    std::string changes;
    auto change = [&](const char* key, double& value, double next) {
        if (value == next) return;
        changes += std::string(changes.empty() ? "" : ", ") + key + " " + timeName(value) + " -> " + timeName(next);
        value = next;
    };
    const double writeInterval = now.writeInterval;
    change("endTime", now.endTime, c.endTime);
    change("writeInterval", now.writeInterval, c.writeInterval);
    change("deltaT", now.deltaT, c.deltaT);
    change("maxCourant", now.maxCourant, c.maxCourant);
    change("maxDiffusion", now.maxDiffusion, c.maxDiffusion);
    change("maxCapillary", now.maxCapillary, c.maxCapillary);
    change("logInterval", now.logInterval, c.logInterval);
    change("maxSpeedRatio", now.maxSpeedRatio, c.maxSpeedRatio);
    if (c.stopAt != now.stopAt) changes += std::string(changes.empty() ? "" : ", ") + "stopAt " + now.stopAt + " -> " + c.stopAt;
    now.stopAt = c.stopAt;
    if (!changes.empty()) log::info("system/controlDict changed at t = " + timeName(time_) + ": " + changes);
    // What the run was set up with: read again only at the next start (a restart).
    std::string later;
    auto note = [&](const char* key, bool differs) { if (differs) later += std::string(later.empty() ? "" : ", ") + key; };
    note("threads", c.threads != now.threads);
    note("backend", c.backend != s_.control.backend);
    note("writeFields", c.writeFields != now.writeFields);
    note("functions", !(c.functions == now.functions));
    if (!later.empty() && later != pendingAtRestart_)
        log::info("system/controlDict: " + later + " changed; the run goes on with the values it started with, and a "
                  "restart (startFrom: latestTime) takes the new ones");
    pendingAtRestart_ = later;
    return now.writeInterval != writeInterval;
}

namespace {
// The signal that asks the run to stop (0: none). A second one ends the process at once.
volatile std::sig_atomic_t stopSignal = 0;
extern "C" void requestStop(int sig) {
    if (stopSignal) {
        std::signal(sig, SIG_DFL);
        std::raise(sig);
    }
    stopSignal = sig;
}
struct StopSignals {
    void (*previousInt)(int), (*previousTerm)(int);
    StopSignals() {
        stopSignal = 0;
        previousInt = std::signal(SIGINT, requestStop);
        previousTerm = std::signal(SIGTERM, requestStop);
    }
    ~StopSignals() {
        std::signal(SIGINT, previousInt);
        std::signal(SIGTERM, previousTerm);
    }
};
} // namespace

template <int D>
void SemiImplicitSolver<D>::run() {
    // An earlier run's summary goes: what ends this run writes its own (reportRun), and a run that never gets
    // there (killed, or failing before its first step) leaves none rather than one of another run. Not before: a
    // run that fails its input checks in the set-up changes nothing in the case.
    {
        std::error_code ec;
        fs::remove(fs::path(s_.caseDir) / "postProcessing" / "solverPerformance.csv", ec);
    }
    ControlSettings& ctl = s_.control;
    const auto wall0 = Clock::now();
    auto lastLog = wall0;
    long lastLogSteps = steps_;
    double lastLogTime = time_;
    double simRate = 0;  // simulated seconds per wall second, smoothed over the last log intervals (the ETA's)
    auto writeEps = [&] { return 1e-9 * ctl.writeInterval; };
    auto nextWriteAfter = [&](double t) { return (std::floor(t / ctl.writeInterval + 1e-6) + 1) * ctl.writeInterval; };
    // A restart heads for the write time the interrupted run was heading for, bit for bit (RunState::nextWrite).
    const bool resume = restarted_ && restart_.writeInterval == ctl.writeInterval && restart_.nextWrite > time_ + writeEps();
    nextWrite_ = resume ? restart_.nextWrite : nextWriteAfter(time_);
    double& nextWrite = nextWrite_;
    double lastWritten = time_;
    const double startTime = time_;  // a restart's ETA and rate count from where it started
    const long startSteps = steps_;
    for (const FunctionObject& f : ctl.functions) functions_.emplace_back(f, s_, time_, restart_.function(f.name));
    {
        std::vector<std::string> names;
        for (const Phase& ph : s_.physics.phases) names.push_back(ph.name);
        double rhoMax = 0;
        for (const Phase& ph : s_.physics.phases) rhoMax = std::max(rhoMax, ph.rho);
        // The physical speed bound: what the characteristic pressure can accelerate the heaviest phase to.
        const double bound = rhoMax > 0 ? std::sqrt(2.0 * pressureScale_ / rhoMax) : 0.0;
        monitor_ = std::make_unique<StabilityMonitor>(s_.caseDir, names, bound, time_, steps_);
        monitor_->setInitialVolumes(restart_.initialPhaseVolume);
    }
    controlDictStamp_ = s_.controlDictTime;
    const StopSignals signals;
    // The summary of a run that fails, written on the way out; nothing it does may hide the failure itself.
    auto reportFailure = [&]() noexcept {
        try {
            reportRun(seconds(wall0, Clock::now()), startSteps, "failed");
        } catch (...) {
        }
    };
    std::string stopReason;
    double attempted = time_;
    try {
        // The start directory gets the computed rest pressure (and the starting pressure), as potentialFoam writes
        // its initial field into 0/: what the function objects see at the start is then what the utilities read.
        if (writeStartState_) {
            write();
            log::info("wrote the rest pressure (restState: equilibrium) to " + timeName(time_) + "/particles.vtu");
        }
        executeFunctions(true);
        int timeDigits = 6;
        auto checkTimeNames = [&] {  // names that tell the write times apart (OpenFOAM's timePrecision), never fewer
            const int digits = timePrecision(ctl.endTime, ctl.writeInterval);
            if (digits <= timeDigits) return;
            timeDigits = digits;
            setTimePrecision(digits);
            log::info("time directories are named with " + std::to_string(digits) + " significant digits, so that "
                      "writeInterval " + timeName(ctl.writeInterval) + " tells them apart up to endTime " +
                      timeName(ctl.endTime));
        };
        checkTimeNames();
        {
            // What the step will be at the start (later the flow's speed can make it smaller through the Courant
            // limit), and so about what the run costs: the limit that sets it is the setting to change.
            std::string key;
            const double dt0 = stableTimeStep(key);
            const char* rule = key == "maxCapillary" ? " x sqrt(rho l0^3 / (2 pi sigma)) with the lighter phase's density"
                             : key == "maxDiffusion" ? " x l0^2 / nu of the most viscous phase" : "";
            if (dt0 > 0)
                log::info("time step: at most " + formatNumber(dt0) + " s, set by " + key + rule + "; at least " +
                          formatNumber(std::ceil((ctl.endTime - time_) / dt0)) + " steps to endTime (more where the "
                          "flow's speed sets a smaller step through maxCourant)");
        }
        while (true) {
            if (rereadControlDict()) nextWrite = nextWriteAfter(time_);
            checkTimeNames();
            if (stopSignal) stopReason = stopSignal == SIGINT ? "SIGINT" : "SIGTERM";
            else if (ctl.stopAt == "writeNow") stopReason = "stopAt: writeNow in system/controlDict";
            if (!stopReason.empty() || time_ >= ctl.endTime - writeEps()) break;
            double dt = stableTimeStep(dtLimit_);
            // Land exactly on write times and endTime, without leaving a sliver step behind.
            const double target = std::min(nextWrite, ctl.endTime);
            const double remaining = target - time_;
            if (remaining <= dt * (1 + 1e-9)) dt = remaining;
            else if (remaining < 2 * dt) dt = 0.5 * remaining;
            // The last good state is the last one within the physical speed bound: a state already past it (the
            // steps before the divergence guard fires) is no start for a restart.
            if (monitor_->withinBound()) {
                if (device_) device_->keepGood();
                else lastGood_ = ps_;
                lastGoodState_ = runState(time_, steps_);
                goodDtLimit_ = dtLimit_;  // what set the step from it: the setting to change when things go wrong
            }
            attempted = time_ + dt;
            advance(dt);
            if (std::abs(time_ - target) < writeEps()) time_ = target;
            monitorStability(dt);
            const bool writeTime = std::abs(time_ - nextWrite) < writeEps();
            if (writeTime) {
                syncFromDevice();
                nextWrite += ctl.writeInterval;  // first: the run state written records the next one
                write();
                lastWritten = time_;
            }
            executeFunctions(writeTime);
            const auto now = Clock::now();
            if (seconds(lastLog, now) >= ctl.logInterval) {
                const double interval = seconds(lastLog, now);
                const double rate = double(steps_ - lastLogSteps) / interval;
                // The ETA from the recent rate, not the run's mean: where the step collapses (an impact, air trapped
                // at a wall) the mean would promise minutes for what takes half an hour.
                const double recent = (time_ - lastLogTime) / interval;
                simRate = simRate > 0 ? 0.3 * recent + 0.7 * simRate
                                      : (time_ > startTime ? (time_ - startTime) / seconds(wall0, now) : 0.0);
                const double eta = simRate > 0 ? (ctl.endTime - time_) / simRate : 0;
                char buf[320];
                // dt with the controlDict key whose limit set it: what to change to make a run cheaper or safer
                const std::string dtText = formatNumber(dt) + " (" + dtLimit_ + ")";
                std::snprintf(buf, sizeof buf, "t = %-10.5g dt = %-22s PPE %4d it, residual %8.2e   %6.1f steps/s   ETA %s",
                              time_, dtText.c_str(), lastPpe_.iterations, lastPpe_.residual, rate, formatDuration(eta).c_str());
                log::info(buf);
                lastLog = now, lastLogSteps = steps_, lastLogTime = time_;
            }
        }
        if (std::abs(time_ - lastWritten) > writeEps()) {  // a stop or an endTime off the write interval
            syncFromDevice(), write();
            ScopedTimer t(timers_.output);
            for (const auto& f : functions_) f.writeInterfaceAt(ps_, time_);
        }
        if (!stopReason.empty())
            log::info("\nStopped by " + stopReason + " at t = " + timeName(time_) + " (written " + timeName(time_) +
                      "/); continue with " + restartSetting(time_) +
                      (ctl.stopAt == "writeNow" ? " and stopAt: endTime" : "") + " in system/controlDict");
    } catch (const SolverError& e) {
        // Keep what was computed: the last good state as a time directory, the failing one beside it.
        const std::string good = (fs::path(s_.caseDir) / timeName(lastGoodState_.time)).string();
        const std::string failed = (fs::path(s_.caseDir) / (timeName(attempted) + ".failed")).string();
        try {
            if (device_) {  // the device's copy holds the fields; the generation stamp is the host's
                syncFromDevice(), device_->downloadGood(lastGood_);
                lastGood_.generated = ps_.generated;
            }
            if (lastGood_.size() > 0 && std::abs(lastGoodState_.time - lastWritten) > writeEps()) writeState(good, lastGood_, lastGoodState_);
            writePvd(s_.caseDir);
            fs::create_directories(failed);
            // The failing step's own fields, to see what went wrong (the host's; the device keeps its own)
            std::vector<double> surface;
            writeParticles<D>((fs::path(failed) / "particles.vtu").string(), ps_, attempted,
                              device_ ? ExtraFields{} : stepFields(surface));
            const bool earlier = lastGoodState_.time < lastWritten - writeEps();  // later writes were already past the bound
            log::info("the last good state is " + good + "/ (t = " + timeName(lastGoodState_.time) +
                      ", the last with the largest speed within its physical bound), the failing state " + failed +
                      "/; restart from the good one with " +
                      (earlier ? "startFrom: startTime and startTime: " + timeName(lastGoodState_.time) +
                                     " (not latestTime: the time directories written after it, to " + timeName(lastWritten) +
                                     "/, are already past the bound; that restart moves them aside)"
                               : restartSetting(lastGoodState_.time)) +
                      " after the change suggested below");
        } catch (...) {
        }
        reportFailure();
        throw;
    } catch (...) {  // anything else (out of memory, a file system error): at least the summary says it failed
        reportFailure();
        throw;
    }
    reportRun(seconds(wall0, Clock::now()), startSteps, stopReason.empty() ? "endTime" : "stopped");
}

// A phase that lost volume: Eq. (10)'s number-density part takes back, at gamma a step, the compaction that the
// divergence part lets through, which grows with g dt^2 / l0 (README, gamma: the templates run 0.01 at up to about
// 4e-3). A closed box of liquid at rest at deltaT 1e-2 and l0 = 0.01 (0.1) compacted by 12 % in 0.2 s.
template <int D>
std::string SemiImplicitSolver<D>::compactionAdvice(double largestDt) const {
    const double g = norm(gravity_);
    if (!(g > 0) || !(largestDt > 0)) return "";
    const double ratio = g * largestDt * largestDt / c_.l0;
    if (ratio <= 4e-3) return "";
    char buf[320];
    std::snprintf(buf, sizeof buf, "g dt^2 / l0 reached %.3g in this run (the templates run gamma = 0.01 at up to about 4e-3; "
                  "README, gamma): a smaller deltaT in system/controlDict, or a larger gamma (a shorter densityRelaxationTime) "
                  "in system/mpsSchemes, takes back more of the compaction; ", ratio);
    return buf;
}

// The controlDict setting that restarts from the time directory of t: latestTime, unless the case holds later ones
// (an earlier run's, which a start from 0 overwrites only as far as it gets).
template <int D>
std::string SemiImplicitSolver<D>::restartSetting(double t) const {
    const auto times = listTimes(s_.caseDir);
    if (times.empty() || times.back().second <= t + 1e-9 * s_.control.writeInterval) return "startFrom: latestTime";
    return "startFrom: startTime and startTime: " + timeName(t) + " (not latestTime: the case holds later time "
           "directories of an earlier run, to " + times.back().first + "/; that restart moves them aside)";
}

// The closing summary, in the log and in postProcessing/solverPerformance.csv (its column `end`: endTime, stopped or
// failed), after a failure too: the file then describes this run, not an earlier one, and says how it ended.
template <int D>
void SemiImplicitSolver<D>::reportRun(double wall, long startSteps, const std::string& end) {
    timers_.total = wall;
    // Steps of this run (a restart continues the step count of the run before it): they pair with its wall time.
    const long runSteps = steps_ - startSteps;
    const double rate = wall > 0 ? double(ps_.size()) * double(runSteps) / wall : 0;
    auto share = [&](double x) { return wall > 0 ? x / wall : 0.0; };
    const std::string stepsText = runSteps == steps_ ? std::to_string(steps_) + " steps"
                                                     : std::to_string(steps_) + " steps (" + std::to_string(runSteps) + " in this run)";
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "\n%s: %zu particles (%zu fluid), %s, wall time %.2f s, %.3g particle-steps/s\n"
                  "  share of time: neighbour search %.1f%%, forces %.1f%%, PPE assembly %.1f%%, PPE solve %.1f%%, output %.1f%%",
                  end == "failed" ? "Failed" : "End", ps_.size(), ps_.count(fluidKind), stepsText.c_str(), wall, rate,
                  100 * share(timers_.neighbourSearch), 100 * share(timers_.forces), 100 * share(timers_.ppeAssembly),
                  100 * share(timers_.ppeSolve), 100 * share(timers_.output));
    log::info(buf);
    if (monitor_) {
        for (const std::string& line : monitor_->summary()) log::info(line);
        if (end != "failed") {  // a failure's own message says what went wrong and what to change
            const bool stopped = end == "stopped";
            for (const std::string& line : monitor_->warnings(stepAdvice(), compactionAdvice(monitor_->largestStep()), stopped))
                log::warning(line);
            for (const std::string& line : monitor_->notes(stopped)) log::info("  note: " + line);
            for (const auto& f : functions_)
                if (const std::string note = f.dispersalNote(); !note.empty()) log::info("  note: " + note);
        }
    }
    const fs::path pp = fs::path(s_.caseDir) / "postProcessing";
    fs::create_directories(pp);
    std::ofstream csv(pp / "solverPerformance.csv");
    csv << "particles,fluid_particles,steps,wall_time_s,particle_steps_per_s,neighbour_search,forces,ppe_assembly,ppe_solve,"
           "output,end\n";
    csv << ps_.size() << ',' << ps_.count(fluidKind) << ',' << runSteps << ',' << wall << ',' << rate << ','
        << share(timers_.neighbourSearch) << ',' << share(timers_.forces) << ',' << share(timers_.ppeAssembly) << ','
        << share(timers_.ppeSolve) << ',' << share(timers_.output) << ',' << end << '\n';
}

template class SemiImplicitSolver<2>;
template class SemiImplicitSolver<3>;
template SceneContents sceneContents<2>(const CaseSettings&, const ParticleSet<2>&, const LatticeBox&);
template SceneContents sceneContents<3>(const CaseSettings&, const ParticleSet<3>&, const LatticeBox&);

} // namespace mmps
