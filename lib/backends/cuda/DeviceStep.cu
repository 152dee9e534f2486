// The CUDA backend's step (DeviceStep.hpp). Each pass is a per-particle function of lib/models or
// lib/operators, the same one the CPU step runs, launched by cuda::forEachParticle; the order of the passes
// is the CPU step's (SemiImplicitSolver<D>::advance), so that the CPU run is the GPU run's reference.
#include "backends/cuda/CudaLauncher.cuh"
#include "backends/cuda/DeviceStep.hpp"

#include "models/DensitySmoothing.hpp"
#include "models/PressureGradient.hpp"
#include "models/Viscosity.hpp"
#include "models/ViscousStress.hpp"
#include "operators/MpsOperators.hpp"

#include <thrust/binary_search.h>
#include <thrust/device_ptr.h>
#include <thrust/execution_policy.h>
#include <thrust/functional.h>
#include <thrust/gather.h>
#include <thrust/inner_product.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/reduce.h>
#include <thrust/scan.h>
#include <thrust/sequence.h>
#include <thrust/sort.h>
#include <thrust/transform_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

namespace mmps::cuda {

bool deviceAvailable(std::string& description) {
    int count = 0;
    const cudaError_t e = cudaGetDeviceCount(&count);
    if (e == cudaErrorInsufficientDriver) {  // a device whose driver is older than this build's CUDA runtime
        int driver = 0, runtime = 0;
        cudaDriverGetVersion(&driver), cudaRuntimeGetVersion(&runtime);
        description = "the CUDA driver (version " + std::to_string(driver) + ") is older than this build's CUDA runtime (" +
                      std::to_string(runtime) + "): update the driver, or build mmps with a CUDA toolkit the driver supports";
        return false;
    }
    if (e == cudaErrorNoDevice) {
        description = std::string("this machine has no CUDA device (") + cudaGetErrorString(e) + ")";
        return false;
    }
    if (e != cudaSuccess) {
        description = std::string("no usable CUDA device (") + cudaGetErrorString(e) + ")";
        return false;
    }
    if (count == 0) {
        description = "no CUDA device on this machine";
        return false;
    }
    cudaDeviceProp prop;
    check(cudaGetDeviceProperties(&prop, 0), "cudaGetDeviceProperties");
    description = std::string(prop.name) + " (compute capability " + std::to_string(prop.major) + "." +
                  std::to_string(prop.minor) + ", " + std::to_string(prop.totalGlobalMem >> 20) + " MiB)";
    // The kernels are built for 9.0 and its PTX (lib/backends/cuda/CMakeLists.txt), which older devices cannot run.
    if (prop.major < 9) {
        description += ", older than this build's kernels (compute capability 9.0): rebuild with its architecture in "
                       "CUDA_ARCHITECTURES of lib/backends/cuda/CMakeLists.txt";
        return false;
    }
    return true;
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    check(cudaDeviceSynchronize(), "step");
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

template <class T>
thrust::device_ptr<T> dp(T* p) { return thrust::device_pointer_cast(p); }
template <class T>
thrust::device_ptr<const T> dp(const T* p) { return thrust::device_pointer_cast(p); }

// Rows of a symmetric system as a matrix-free operator or a CSR matrix, for pcg().
struct CsrMatrix {
    const int* rowPtr;
    const int* col;
    const double* val;
    MMPS_HD double row(int r, const double* x) const {
        double s = 0;
        for (int k = rowPtr[r]; k < rowPtr[r + 1]; ++k) s += val[k] * x[col[k]];
        return s;
    }
};

// The rows of one velocity component of the implicit viscous system (ImplicitViscosity<D>), matrix-free.
template <int D>
struct ViscousRows {
    ParticleView<D> v;
    MpsConstants c;
    BoxWalls<D> walls;
    ViscosityMean mean;
    const int *ro, *pr;
    double dt;
    int axis;
    MMPS_HD double diagonal(int row) const {
        const int i = pr[row];
        double d = v.rho[i] / dt;
        const int ax = axis;
        forEachViscousPair(i, v, c, walls, mean, [&](int j, const double* sign, double a) {
            d += a;
            if (j == i) d -= sign[ax] * a;
        });
        return d;
    }
    MMPS_HD double row(int row, const double* xv) const {
        const int i = pr[row];
        double d = v.rho[i] / dt, off = 0;
        const int ax = axis;
        const int* rowOf = ro;
        forEachViscousPair(i, v, c, walls, mean, [&](int j, const double* sign, double a) {
            d += a;
            if (j == i) d -= sign[ax] * a;
            else off -= sign[ax] * a * xv[rowOf[j]];
        });
        return d * xv[row] + off;
    }
};

} // namespace

template <int D>
struct DeviceState {
    DeviceStepSetup<D> s;
    int n = 0, phases = 0, cells = 0;
    CellGridView<D> grid;
    // particle arrays (the CPU's ParticleSet) and the per-particle material
    DeviceArray<Vec<D>> position, velocity;
    DeviceArray<double> pressure;
    DeviceArray<double> restPressure;  // empty unless compressibility.restState: equilibrium
    DeviceArray<Vec<D>> pressureAcceleration;  // empty unless viscosity.pressurePredictor
    DeviceArray<std::int64_t> id;
    DeviceArray<int> kind, phase;
    DeviceArray<double> phaseRho, rho, smoothedRho, mu;
    // per-phase tables
    DeviceArray<double> tableRho, tableMu, soundSpeed, dampingTime;
    DeviceArray<double> previousPressure;  // P^n, with acoustic damping
    // the step's work arrays
    DeviceArray<Vec<D>> uStar, uNew, acceleration, shift;
    DeviceArray<VelocityGradient<D>> gradU;  // viscosity.stress: full
    DeviceArray<double> numberDensity, source, diagonal;
    DeviceArray<int> neighbourCount;
    DeviceArray<char> inSystem;
    DeviceArray<char> viscousRow;  // implicit viscosity: the rows of its systems (the fluid particles)
    DeviceArray<double> fractions, raw, kappa;
    DeviceArray<Vec<D>> normal;
    DeviceArray<char> transition;
    // neighbour grid: cell of each particle, particles sorted by cell, start of each cell
    DeviceArray<int> cellOf, cellKey, sorted, cellStart;
    // linear systems
    DeviceArray<int> rowOf, particleOfRow, rowPtr, col;
    DeviceArray<double> val, b, x, r, z, p, q, invDiagonal;
    // reorder scratch and the last good state
    DeviceArray<Vec<D>> scratchVec, goodPosition, goodVelocity, goodPressureAcceleration;
    DeviceArray<double> scratchDouble, goodPressure, goodRestPressure;
    DeviceArray<std::int64_t> scratchId, goodId;
    DeviceArray<int> scratchInt, goodKind, goodPhase;
    DeviceArray<int> flag;  // one int for atomics
    DeviceArray<double> perParticle;

    // surfaceTension.model: pressureJump: the step's curvature as the jump of Eqs. (12)-(13); inactive otherwise.
    LaplaceJump laplaceJump() const {
        LaplaceJump jump;
        if (s.laplaceJump) jump.kappa = kappa.data(), jump.table = s.table;
        return jump;
    }

    ParticleView<D> view(const Vec<D>* u) const {
        ParticleView<D> v;
        v.n = n;
        v.position = position.data();
        v.velocity = u;
        v.pressure = pressure.data();
        v.kind = kind.data();
        v.phase = phase.data();
        v.rho = rho.data();
        v.mu = mu.data();
        v.grid = grid;
        return v;
    }

    // The cell list (CellGrid<D>::build): a stable sort of particle indices by cell, so that particles visit
    // their neighbours in the CPU's order. Returns the first particle outside the grid, or -1.
    int buildGrid() {
        const CellGridView<D> g = grid;
        const Vec<D> lower = s.gridLower, upper = s.gridUpper;
        const Vec<D>* x = position.data();
        int* cell = cellOf.data();
        int* outside = flag.data();
        const int none = std::numeric_limits<int>::max();
        check(cudaMemcpy(outside, &none, sizeof(int), cudaMemcpyHostToDevice), "grid flag");
        forEachParticle(n, [=] __device__(int i) {
            int c[D];
            bool inside = true;
            for (int k = 0; k < D; ++k) {
                inside = inside && x[i][k] >= lower[k] && x[i][k] <= upper[k];  // false for NaN
                c[k] = g.cellCoord(x[i][k], k);
            }
            cell[i] = g.linear(c);
            if (!inside) atomicMin(outside, i);
        });
        check(cudaMemcpy(cellKey.data(), cell, sizeof(int) * n, cudaMemcpyDeviceToDevice), "grid keys");
        thrust::sequence(thrust::device, dp(sorted.data()), dp(sorted.data()) + n);
        thrust::stable_sort_by_key(thrust::device, dp(cellKey.data()), dp(cellKey.data()) + n, dp(sorted.data()));
        thrust::lower_bound(thrust::device, dp(cellKey.data()), dp(cellKey.data()) + n, thrust::counting_iterator<int>(0),
                            thrust::counting_iterator<int>(cells + 1), dp(cellStart.data()));
        int first = none;
        check(cudaMemcpy(&first, outside, sizeof(int), cudaMemcpyDeviceToHost), "grid flag");
        return first == none ? -1 : first;
    }

    template <class T>
    void permute(DeviceArray<T>& a, DeviceArray<T>& scratch) {
        thrust::gather(thrust::device, dp(sorted.data()), dp(sorted.data()) + n, dp(a.data()), dp(scratch.data()));
        a.swap(scratch);
    }

    // Per-particle density and viscosity from the phase (SemiImplicitSolver<D>::updateMaterial).
    void updateMaterial() {
        const int* k = kind.data();
        const int* ph = phase.data();
        const double *tr = tableRho.data(), *tm = tableMu.data();
        const double wr = s.wallRho, wm = s.wallMu;
        double *pr = phaseRho.data(), *r = rho.data(), *m = mu.data();
        forEachParticle(n, [=] __device__(int i) {
            const bool fluid = k[i] == fluidKind;
            pr[i] = fluid ? tr[ph[i]] : wr;
            m[i] = fluid ? tm[ph[i]] : wm;
            r[i] = pr[i];
        });
    }

    double dot(const double* a, const double* c, int m) const {
        return thrust::inner_product(thrust::device, dp(a), dp(a) + m, dp(c), 0.0);
    }

    // Conjugate gradients with a Jacobi preconditioner, Eigen's algorithm and stopping rule (|r| < tol |b|),
    // from the guess in x. rowOf(r, x) gives (A x)_r.
    template <class Rows>
    DeviceSolve pcg(int m, Rows rows, const SolutionSettings& settings) {
        DeviceSolve res;
        if (m == 0) return res;
        double *xr = x.data(), *rr = r.data(), *zr = z.data(), *pv = p.data(), *qv = q.data();
        const double *br = b.data(), *inv = invDiagonal.data();
        const double bNorm2 = dot(br, br, m);
        if (bNorm2 == 0) {
            check(cudaMemset(xr, 0, sizeof(double) * m), "pcg");
            return res;
        }
        forEachParticle(m, [=] __device__(int i) { rr[i] = br[i] - rows.row(i, xr); });
        const double threshold = std::max(settings.tolerance * settings.tolerance * bNorm2,
                                          std::numeric_limits<double>::min());
        double r2 = dot(rr, rr, m);
        int it = 0;
        if (r2 >= threshold) {
            forEachParticle(m, [=] __device__(int i) { zr[i] = inv[i] * rr[i], pv[i] = zr[i]; });
            double rz = dot(rr, zr, m);
            while (it < settings.maxIter) {
                forEachParticle(m, [=] __device__(int i) { qv[i] = rows.row(i, pv); });
                const double alpha = rz / dot(pv, qv, m);
                forEachParticle(m, [=] __device__(int i) { xr[i] += alpha * pv[i], rr[i] -= alpha * qv[i]; });
                r2 = dot(rr, rr, m);
                if (!(r2 >= threshold)) break;  // also ends on NaN
                forEachParticle(m, [=] __device__(int i) { zr[i] = inv[i] * rr[i]; });
                const double rzOld = rz;
                rz = dot(rr, zr, m);
                const double beta = rz / rzOld;
                forEachParticle(m, [=] __device__(int i) { pv[i] = zr[i] + beta * pv[i]; });
                ++it;
            }
        }
        // Converged as Eigen judges it (the recursive residual within the tolerance) and as SymmetricSolver
        // then checks it (the true residual within ten times the tolerance).
        const bool reached = std::sqrt(r2 / bNorm2) <= settings.tolerance;
        forEachParticle(m, [=] __device__(int i) { rr[i] = br[i] - rows.row(i, xr); });
        res.iterations = it;
        res.residual = std::sqrt(dot(rr, rr, m) / bNorm2);
        res.converged = reached && res.residual <= settings.tolerance * 10;
        return res;
    }

    void reserveSystem(int m, std::size_t entries) {
        b.resize(m), x.resize(m), r.resize(m), z.resize(m), p.resize(m), q.resize(m), invDiagonal.resize(m);
        rowPtr.resize(m + 1);
        col.resize(entries), val.resize(entries);
    }

    // Rows numbered in particle order among the particles with flag[i] (PressurePoisson's numbering).
    int numberRows(const char* selected) {
        int* ro = rowOf.data();
        forEachParticle(n, [=] __device__(int i) { ro[i] = selected[i] ? 1 : 0; });
        const int last = n > 0 ? [&] { int v; check(cudaMemcpy(&v, ro + n - 1, sizeof(int), cudaMemcpyDeviceToHost), "rows"); return v; }() : 0;
        thrust::exclusive_scan(thrust::device, dp(ro), dp(ro) + n, dp(ro));
        int m = 0;
        if (n > 0) check(cudaMemcpy(&m, ro + n - 1, sizeof(int), cudaMemcpyDeviceToHost), "rows");
        m += last;
        int* pr = particleOfRow.data();
        forEachParticle(n, [=] __device__(int i) {
            if (selected[i]) pr[ro[i]] = i;
            else ro[i] = -1;
        });
        return m;
    }

    // Eqs. (11) and (13): the PPE rows of PressurePoisson<D>::assemble, in CSR, then solved; p = 0 off the system.
    DeviceSolve solvePressure(double dt, DeviceStepReport& report) {
        auto t0 = Clock::now();
        const ParticleView<D> v = view(uStar.data());
        const MpsConstants c = s.c;
        const int m = numberRows(inSystem.data());
        report.unknowns = m;
        const int* ro = rowOf.data();
        const int* pr = particleOfRow.data();
        reserveSystem(m, 0);
        int* start = rowPtr.data();
        forEachParticle(m, [=] __device__(int row) {
            const int i = pr[row];
            int count = 1;
            v.forEachNeighbour(i, c.reL, [&](int j, const Vec<D>&, double) {
                if (j != i && ro[j] >= 0) ++count;
            });
            start[row] = count;
        });
        thrust::exclusive_scan(thrust::device, dp(start), dp(start) + m + 1, dp(start));
        int entries = 0;
        check(cudaMemcpy(&entries, start + m, sizeof(int), cudaMemcpyDeviceToHost), "ppe");
        col.resize(entries), val.resize(entries);
        int* cl = col.data();
        double* vl = val.data();
        double *bv = b.data(), *xv = x.data(), *inv = invDiagonal.data();
        const double* src = source.data();
        const double* diag = s.compressible ? diagonal.data() : nullptr;
        const double* pold = pressure.data();
        forEachParticle(m, [=] __device__(int row) {
            const int i = pr[row];
            double d = diag ? diag[i] : 0.0;
            int k = start[row] + 1;
            v.forEachNeighbour(i, c.reL, [&](int j, const Vec<D>&, double dist) {
                if (j == i || !carriesPressure(v.kind[j])) return;
                const double a = ppeCoefficient<D>(dist, v.rho[i], v.rho[j], c);
                d += a;
                if (ro[j] >= 0) cl[k] = ro[j], vl[k] = -a, ++k;
            });
            cl[start[row]] = row, vl[start[row]] = d;
            inv[row] = d != 0 ? 1.0 / d : 1.0;
            bv[row] = src[i];
            xv[row] = pold[i];
        });
        report.ppeAssembly += since(t0);
        t0 = Clock::now();
        const DeviceSolve res = pcg(m, CsrMatrix{start, cl, vl}, s.ppe);
        double* pn = pressure.data();
        forEachParticle(n, [=] __device__(int i) { pn[i] = ro[i] >= 0 ? xv[ro[i]] : 0.0; });
        report.ppeSolve += since(t0);
        return res;
    }

    // The implicit viscous step of ImplicitViscosity<D>::predict, matrix-free: for each component k,
    // (rho_i/dt + sum a) u_i - sum sign_k a u_j = rho_i (u_i^n/dt + a_i^explicit), over forEachViscousPair.
    DeviceSolve solveViscosity(double dt) {
        const ParticleView<D> v = view(velocity.data());
        const MpsConstants c = s.c;
        const BoxWalls<D> walls = s.walls;
        const int* k = kind.data();
        char* fluid = viscousRow.data();  // not inSystem: that is the PPE's, which the host reads after a failed step
        forEachParticle(n, [=] __device__(int i) { fluid[i] = k[i] == fluidKind; });
        const int m = numberRows(fluid);
        const int* ro = rowOf.data();
        const int* pr = particleOfRow.data();
        reserveSystem(m, 0);
        DeviceSolve worst;
        int iterations = 0;
        const Vec<D>* acc = acceleration.data();
        Vec<D>* us = uStar.data();
        double *bv = b.data(), *xv = x.data(), *inv = invDiagonal.data();
        for (int axis = 0; axis < D; ++axis) {
            const ViscousRows<D> rows{v, c, walls, s.viscosityMean, ro, pr, dt, axis};
            forEachParticle(m, [=] __device__(int row) {
                const int i = pr[row];
                const double d = rows.diagonal(row);
                inv[row] = 1.0 / d;
                bv[row] = v.rho[i] * (v.velocity[i][axis] / dt + acc[i][axis]);
                xv[row] = v.velocity[i][axis];
            });
            const DeviceSolve res = pcg(m, rows, s.viscous);
            iterations += res.iterations;
            if ((worst.converged && !res.converged) || (worst.converged == res.converged && res.residual > worst.residual))
                worst = res;
            forEachParticle(m, [=] __device__(int row) { us[pr[row]][axis] = xv[row]; });
        }
        worst.iterations = iterations;
        return worst;
    }

    void copyState(bool toGood) {
        auto copy = [&](auto& a, auto& g) {
            if (toGood) g.resize(a.size()), check(cudaMemcpy(g.data(), a.data(), a.bytes(), cudaMemcpyDeviceToDevice), "keep");
        };
        copy(position, goodPosition), copy(velocity, goodVelocity), copy(pressure, goodPressure);
        copy(id, goodId), copy(kind, goodKind), copy(phase, goodPhase);
        if (restPressure.size()) copy(restPressure, goodRestPressure);
        if (pressureAcceleration.size()) copy(pressureAcceleration, goodPressureAcceleration);
    }
};

template <int D>
DeviceStep<D>::DeviceStep(const DeviceStepSetup<D>& setup, const ParticleSet<D>& ps) : impl_(std::make_unique<DeviceState<D>>()) {
    DeviceState<D>& m = *impl_;
    m.s = setup;
    m.n = int(ps.size());
    m.phases = int(setup.phaseRho.size());
    // The grid of CellGrid<D>'s constructor.
    m.grid.origin = setup.gridLower;
    m.grid.cellSize = setup.cellSize;
    m.cells = 1;
    for (int k = 0; k < D; ++k) {
        m.grid.dims[k] = std::max(1, int(std::ceil((setup.gridUpper[k] - setup.gridLower[k]) / setup.cellSize)));
        m.cells *= m.grid.dims[k];
    }
    const int n = m.n;
    m.position.upload(ps.position), m.velocity.upload(ps.velocity), m.pressure.upload(ps.pressure);
    m.id.upload(ps.id), m.kind.upload(ps.kind), m.phase.upload(ps.phase);
    if (ps.restPressure.size() == ps.size()) m.restPressure.upload(ps.restPressure);
    if (setup.pressurePredictor) m.pressureAcceleration.upload(ps.pressureAcceleration);  // the solver sized it
    m.tableRho.upload(setup.phaseRho), m.tableMu.upload(setup.phaseMu), m.soundSpeed.upload(setup.soundSpeed);
    if (setup.acousticDamping) m.dampingTime.upload(setup.dampingTime), m.previousPressure.resize(n);
    m.phaseRho.resize(n), m.rho.resize(n), m.smoothedRho.resize(n), m.mu.resize(n);
    m.uStar.resize(n), m.uNew.resize(n), m.acceleration.resize(n);
    if (setup.viscousStressTranspose) m.gradU.resize(n);
    if (setup.particleShifting) m.shift.resize(n);
    m.numberDensity.resize(n), m.source.resize(n), m.diagonal.resize(n), m.neighbourCount.resize(n), m.inSystem.resize(n);
    if (setup.implicitViscosity) m.viscousRow.resize(n);
    if (setup.surfaceTension) {
        m.fractions.resize(std::size_t(n) * m.phases), m.raw.resize(n), m.kappa.resize(n), m.normal.resize(n),
            m.transition.resize(n);
    }
    m.cellOf.resize(n), m.cellKey.resize(n), m.sorted.resize(n), m.cellStart.resize(m.cells + 1);
    m.rowOf.resize(n), m.particleOfRow.resize(n);
    m.scratchVec.resize(n), m.scratchDouble.resize(n), m.scratchId.resize(n), m.scratchInt.resize(n);
    m.flag.resize(1), m.perParticle.resize(n);
    m.grid.cellStart = m.cellStart.data();
    m.grid.sorted = m.sorted.data();
    m.updateMaterial();
    check(cudaDeviceSynchronize(), "upload");
}

template <int D>
DeviceStep<D>::~DeviceStep() = default;

template <int D>
DeviceStepReport DeviceStep<D>::advance(double dt, bool reorder) {
    DeviceState<D>& m = *impl_;
    const DeviceStepSetup<D>& s = m.s;
    const int n = m.n;
    DeviceStepReport report;
    auto fail = [&](int outside, const char* stage) {
        report.outside = outside, report.stage = stage;
        return report;
    };
    auto t0 = Clock::now();
    if (reorder) {  // keep neighbours close in memory
        if (int o = m.buildGrid(); o >= 0) return fail(o, "before the step");
        m.permute(m.position, m.scratchVec), m.permute(m.velocity, m.scratchVec);
        m.permute(m.pressure, m.scratchDouble), m.permute(m.id, m.scratchId);
        m.permute(m.kind, m.scratchInt), m.permute(m.phase, m.scratchInt);
        if (m.restPressure.size()) m.permute(m.restPressure, m.scratchDouble);
        if (m.pressureAcceleration.size()) m.permute(m.pressureAcceleration, m.scratchVec);
        m.grid.cellStart = m.cellStart.data(), m.grid.sorted = m.sorted.data();
        m.updateMaterial();
    }
    if (int o = m.buildGrid(); o >= 0) return fail(o, "before the step");
    report.neighbourSearch += since(t0);

    t0 = Clock::now();
    const MpsConstants c = s.c;
    if (s.densitySmoothing || s.localWallDensity) {  // Eq. (3) and the walls' density, as the CPU's updateDensity
        const ParticleView<D> v = m.view(m.velocity.data());
        const double* pr = m.phaseRho.data();
        double* sm = m.smoothedRho.data();
        const double re = c.reG, selfWeight = s.densitySelfWeight * c.n0G;
        const bool smoothFluid = s.densitySmoothing, localWalls = s.localWallDensity;
        forEachParticle(n, [=] __device__(int i) {
            sm[i] = particleDensity(i, v, pr, re, selfWeight, smoothFluid, localWalls);
        });
        m.rho.swap(m.smoothedRho);
    }

    // Prediction: u* = u^n + dt (F^V/rho + g + F^S/rho); r* = r^n + dt u*.
    {
        const ParticleView<D> v = m.view(m.velocity.data());
        if (s.surfaceTension)
            computeCurvature(v, s.table, s.surface,
                             CurvatureArrays<D>{m.fractions.data(), m.normal.data(), m.transition.data(), m.raw.data(),
                                                m.kappa.data()},
                             Launcher{});
        const bool implicit = s.implicitViscosity;
        const bool viscosity = s.viscosity && !implicit;
        const bool surfaceForce = s.surfaceTension && !s.laplaceJump;  // else the jump of Eq. (12) carries it
        const Vec<D> g = s.gravity;
        const BoxWalls<D> walls = s.walls;
        const ViscosityMean mean = s.viscosityMean;
        const double* kappa = m.kappa.data();
        const char* transition = m.transition.data();
        const double* pr = m.phaseRho.data();
        const SurfaceTensionTable table = s.table;
        const SurfaceTensionParameters sp = s.surface;
        Vec<D>* us = m.uStar.data();
        Vec<D>* acc = m.acceleration.data();
        const Vec<D>* pressureShare = s.pressurePredictor ? m.pressureAcceleration.data() : nullptr;
        const bool stressTranspose = s.viscousStressTranspose;
        VelocityGradient<D>* gradU = stressTranspose ? m.gradU.data() : nullptr;
        if (stressTranspose)
            forEachParticle(n, [=] __device__(int i) {
                if (v.kind[i] == fluidKind) gradU[i] = velocityGradient(i, v, c.reG, c.n0G);
            });
        forEachParticle(n, [=] __device__(int i) {
            if (v.kind[i] != fluidKind) { us[i] = Vec<D>::zero(); return; }
            Vec<D> a = g;
            if (viscosity) a += viscousAcceleration(i, v, c, walls, mean);
            if (stressTranspose) a += viscousStressTransposeAcceleration(i, v, gradU, c.reG, c.n0G);
            if (surfaceForce && transition[i]) a += surfaceTensionAcceleration(i, v, pr, kappa[i], table, sp);
            if (pressureShare) a += pressureShare[i];
            if (implicit) acc[i] = a;
            else us[i] = v.velocity[i] + a * dt;
        });
        if (implicit) report.viscous = m.solveViscosity(dt);
        if (!(report.viscous.residual <= 1.0)) {  // diverged: the host reports it with the particles where they were
            report.forces += since(t0);
            return report;
        }
        if (pressureShare) {  // SemiImplicitSolver::advance: the pressure's share leaves u* before the projection
            const int* kd = m.kind.data();
            forEachParticle(n, [=] __device__(int i) {
                if (kd[i] == fluidKind) us[i] -= pressureShare[i] * dt;
            });
        }
        Vec<D>* x = m.position.data();
        const int* k = m.kind.data();
        forEachParticle(n, [=] __device__(int i) {
            if (k[i] == fluidKind) x[i] += us[i] * dt;
        });
    }
    report.forces += since(t0);
    if (!(report.viscous.residual <= 1.0)) return report;  // the host reports the diverged viscous step

    t0 = Clock::now();
    if (int o = m.buildGrid(); o >= 0) return fail(o, "after the prediction");
    report.neighbourSearch += since(t0);

    // PPE source, Eqs. (10)-(11): number density n*, free surface, source term, compressible diagonal.
    t0 = Clock::now();
    {
        const ParticleView<D> v = m.view(m.uStar.data());
        const double gamma = mixedSourceGamma(s.gamma, s.densityRelaxationTime, dt);
        const bool detect = s.freeSurface;
        const FreeSurfaceCriterion fs = s.surfaceCriterion;
        double *nd = m.numberDensity.data(), *src = m.source.data(), *diag = m.diagonal.data();
        int* count = m.neighbourCount.data();
        char* in = m.inSystem.data();
        const bool compressible = s.compressible;
        const double* cs = m.soundSpeed.data();
        const double memory = s.mixedCompressibleTerm ? 1.0 - gamma : 0.0;  // as SemiImplicitSolver::compressibleMemory
        const double* rest = m.restPressure.size() ? m.restPressure.data() : nullptr;
        const double* tb = s.acousticDamping ? m.dampingTime.data() : nullptr;
        const LaplaceJump jump = m.laplaceJump();
        const bool wendland = s.wendlandSource;
        forEachParticle(n, [=] __device__(int i) {
            const ContinuitySums sums = continuitySums(i, v, carriesPressure(v.kind[i]) ? v.velocity : nullptr, c, wendland);
            nd[i] = sums.n, count[i] = sums.count;
            in[i] = 0, src[i] = 0;
            double beta = 0, d = 0;  // acoustic damping of this particle's phase; its undamped compressible term
            if (compressible) {
                const double ci = v.kind[i] == fluidKind ? cs[v.phase[i]] : 0.0;
                // SemiImplicitSolver::assemblePressureEquation: acoustic damping solves for Q
                d = ci > 0 ? 1.0 / (v.rho[i] * ci * ci * dt * dt) : 0.0;
                beta = tb && ci > 0 ? tb[v.phase[i]] / dt : 0.0;
                diag[i] = d / (1.0 + beta);
            }
            if (!carriesPressure(v.kind[i])) return;
            if (detect && isFreeSurface(nd[i], count[i], c.n0G, c.neighboursG, fs)) return;
            in[i] = 1;
            src[i] = mixedSource(sums, c, gamma, dt, wendland) + laplaceJumpSource(i, v, c, jump);
            // P^n (the PPE has not run yet) and the rest pressure: SemiImplicitSolver::assemblePressureEquation
            if (compressible)
                src[i] += diag[i] * ((1.0 + beta) * memory - beta) * v.pressure[i] +
                          (rest ? d * (1.0 - memory) * rest[i] : 0.0);  // the CPU's product, bit for bit
        });
        if (detect && gamma > 0 && s.densityPartAwayFromSurface)  // as the CPU's assemblePressureEquation
            forEachParticle(n, [=] __device__(int i) {
                if (in[i] && besideFreeSurface(i, v, in, c.reG))
                    src[i] -= densitySourcePart(continuitySums(i, v, v.velocity, c, wendland), c, gamma, dt, wendland);
            });
    }
    report.ppeAssembly += since(t0);
    if (s.acousticDamping)
        check(cudaMemcpy(m.previousPressure.data(), m.pressure.data(), m.pressure.bytes(), cudaMemcpyDeviceToDevice), "P^n");
    report.ppe = m.solvePressure(dt, report);
    if (!(report.ppe.residual <= 1.0)) return report;

    // Correction: u^{n+1} = u* - dt (1/rho) grad P (Eq. 12), collision (Eqs. 20-21), r^{n+1} = r* + dt (u^{n+1} - u*).
    t0 = Clock::now();
    {
        const ParticleView<D> v = m.view(m.uStar.data());
        PressureGradientScheme pg = s.pressureGradient;
        pg.jump = m.laplaceJump();
        Vec<D>* un = m.uNew.data();
        forEachParticle(n, [=] __device__(int i) {
            un[i] = v.kind[i] == fluidKind ? v.velocity[i] + pressureAcceleration(i, v, c, pg) * dt : Vec<D>::zero();
        });
        if (s.pressurePredictor) {  // for the next step's viscous solve
            Vec<D>* ap = m.pressureAcceleration.data();
            const Vec<D>* us = m.uStar.data();
            forEachParticle(n, [=] __device__(int i) { ap[i] = (un[i] - us[i]) * (1.0 / dt); });
        }
        if (s.acousticDamping) {  // SemiImplicitSolver::relaxPressure
            double* p = m.pressure.data();
            const double* pprev = m.previousPressure.data();
            const double* tb = m.dampingTime.data();
            const double* cs = m.soundSpeed.data();
            const int* kd = m.kind.data();
            const int* ph = m.phase.data();
            const char* in = m.inSystem.data();
            forEachParticle(n, [=] __device__(int i) {
                if (kd[i] != fluidKind || !in[i] || !(cs[ph[i]] > 0)) return;
                const double beta = tb[ph[i]] / dt;
                p[i] = (p[i] + beta * pprev[i]) / (1.0 + beta);
            });
        }
        Vec<D>* u = m.velocity.data();
        if (s.collision) {
            const ParticleView<D> vn = m.view(un);
            const CollisionParameters col = s.collisionParameters;
            forEachParticle(n, [=] __device__(int i) {
                u[i] = vn.kind[i] == fluidKind ? collisionVelocity(i, vn, col) : Vec<D>::zero();
            });
        } else {
            check(cudaMemcpy(u, un, sizeof(Vec<D>) * n, cudaMemcpyDeviceToDevice), "correction");
        }
        Vec<D>* x = m.position.data();
        const Vec<D>* us = m.uStar.data();
        const int* k = m.kind.data();
        const double* pn = m.pressure.data();
        int* bad = m.flag.data();
        const int none = std::numeric_limits<int>::max();
        check(cudaMemcpy(bad, &none, sizeof(int), cudaMemcpyHostToDevice), "state check");
        forEachParticle(n, [=] __device__(int i) {
            if (k[i] == fluidKind) x[i] += (u[i] - us[i]) * dt;
        });
        // Particle shifting at r^{n+1}, on the cell list of r*, as the CPU step.
        if (s.particleShifting) {
            const ParticleView<D> vu = m.view(u);
            const ShiftingParameters sh = s.shifting;
            const char* in = s.freeSurface ? m.inSystem.data() : nullptr;
            Vec<D>* dr = m.shift.data();
            forEachParticle(n, [=] __device__(int i) {
                dr[i] = vu.kind[i] == fluidKind ? shiftDisplacement(i, vu, sh, dt, in) : Vec<D>::zero();
            });
            forEachParticle(n, [=] __device__(int i) { x[i] += dr[i]; });
        }
        // The state's finiteness after the whole step, shifting included (the CPU's checkState).
        forEachParticle(n, [=] __device__(int i) {
            bool finite = isfinite(pn[i]);
            for (int a = 0; a < D; ++a) finite = finite && isfinite(x[i][a]) && isfinite(u[i][a]);
            if (!finite) atomicMin(bad, i);
        });
        int first = none;
        check(cudaMemcpy(&first, bad, sizeof(int), cudaMemcpyDeviceToHost), "state check");
        report.nonFinite = first == none ? -1 : first;
    }
    report.forces += since(t0);
    return report;
}

template <int D>
double DeviceStep<D>::maxSpeed() const {
    const DeviceState<D>& m = *impl_;
    const Vec<D>* u = m.velocity.data();
    const double u2 = thrust::transform_reduce(
        thrust::device, thrust::counting_iterator<int>(0), thrust::counting_iterator<int>(m.n),
        [=] __device__(int i) -> double { return norm2(u[i]); }, 0.0, thrust::maximum<double>());
    return std::sqrt(u2);
}

template <int D>
DeviceStability DeviceStep<D>::stability() {
    DeviceState<D>& m = *impl_;
    DeviceStability st;
    st.outside = m.buildGrid();
    if (st.outside >= 0) return st;
    const ParticleView<D> v = m.view(m.velocity.data());
    const double re = m.s.c.reG;
    const auto first = thrust::counting_iterator<int>(0), last = thrust::counting_iterator<int>(m.n);
    st.minDistance = thrust::transform_reduce(
        thrust::device, first, last,
        [=] __device__(int i) -> double {
            double d = 1e300;
            if (v.kind[i] != fluidKind) return d;
            v.forEachNeighbour(i, re, [&](int j, const Vec<D>&, double r) {
                if (j != i) d = r < d ? r : d;
            });
            return d;
        },
        1e300, thrust::minimum<double>());
    if (!(st.minDistance < 1e300)) st.minDistance = 0;
    st.maxSpeed = maxSpeed();
    st.stranded = thrust::transform_reduce(
        thrust::device, first, last,
        [=] __device__(int i) -> int {
            if (v.kind[i] != fluidKind) return 0;
            int same = 0, other = 0;
            v.forEachNeighbour(i, re, [&](int j, const Vec<D>&, double) {
                if (j == i || v.kind[j] != fluidKind) return;
                if (v.phase[j] == v.phase[i]) ++same;
                else ++other;
            });
            return (same == 0 && other > 0) ? 1 : 0;
        },
        0, thrust::plus<int>());
    const double* nd = m.numberDensity.data();
    double cell = 1;
    for (int k = 0; k < D; ++k) cell *= m.s.c.l0;
    const double n0 = m.s.c.n0G;
    const char* in = m.inSystem.data();
    const bool freeSurface = m.s.freeSurface;
    const double reG = m.s.c.reG;
    st.phaseVolume.assign(m.phases, 0.0);
    for (int ph = 0; ph < m.phases; ++ph)
        st.phaseVolume[ph] = thrust::transform_reduce(
            thrust::device, first, last,
            [=] __device__(int i) -> double {
                return v.kind[i] == fluidKind && v.phase[i] == ph ? monitoredVolume(i, v, in, reG, cell, n0, nd[i], freeSurface) : 0.0;
            },
            0.0, thrust::plus<double>());
    return st;
}

template <int D>
void DeviceStep<D>::download(ParticleSet<D>& ps, std::vector<double>* numberDensity, std::vector<double>* density,
                             std::vector<double>* curvature, std::vector<char>* inSystem) const {
    const DeviceState<D>& m = *impl_;
    ps.resize(m.n);
    m.position.download(ps.position), m.velocity.download(ps.velocity), m.pressure.download(ps.pressure);
    m.id.download(ps.id), m.kind.download(ps.kind), m.phase.download(ps.phase);
    if (m.restPressure.size()) m.restPressure.download(ps.restPressure);
    if (m.pressureAcceleration.size()) m.pressureAcceleration.download(ps.pressureAcceleration);
    if (numberDensity) m.numberDensity.download(*numberDensity);
    if (density) m.rho.download(*density);
    if (curvature && m.s.surfaceTension) m.kappa.download(*curvature);
    if (inSystem) m.inSystem.download(*inSystem);
}

template <int D>
void DeviceStep<D>::keepGood() { impl_->copyState(true); }

template <int D>
void DeviceStep<D>::downloadGood(ParticleSet<D>& ps) const {
    const DeviceState<D>& m = *impl_;
    ps.resize(m.goodPosition.size());
    m.goodPosition.download(ps.position), m.goodVelocity.download(ps.velocity), m.goodPressure.download(ps.pressure);
    m.goodId.download(ps.id), m.goodKind.download(ps.kind), m.goodPhase.download(ps.phase);
    if (m.goodRestPressure.size()) m.goodRestPressure.download(ps.restPressure);
    if (m.goodPressureAcceleration.size()) m.goodPressureAcceleration.download(ps.pressureAcceleration);
}

template class DeviceStep<2>;
template class DeviceStep<3>;

} // namespace mmps::cuda
