// Each per-particle kernel of the CPU backend, launched from a CUDA kernel: the headers compile for the
// device unchanged ("kernels once, two launchers"). The CUDA backend's launchers will look like these.
#include "models/Collision.hpp"
#include "models/DensitySmoothing.hpp"
#include "models/FreeSurface.hpp"
#include "models/PressureGradient.hpp"
#include "models/SurfaceTension.hpp"
#include "models/Viscosity.hpp"
#include "operators/MpsOperators.hpp"

namespace mmps::cuda {

template <int D>
__global__ void predictKernel(ParticleView<D> p, MpsConstants c, BoxWalls<D> walls, Vec<D> g, double dt, Vec<D>* uStar) {
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= p.n || p.kind[i] != fluidKind) return;
    uStar[i] = p.velocity[i] + (g + viscousAcceleration(i, p, c, walls)) * dt;
}

template <int D>
__global__ void sourceKernel(ParticleView<D> p, MpsConstants c, FreeSurfaceCriterion fs, double gamma, double dt,
                             double* n, char* surface, double* source) {
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= p.n) return;
    int count = 0;
    n[i] = numberDensity(i, p, c.reG, &count);
    surface[i] = isFreeSurface(n[i], count, c.n0G, c.neighboursG, fs);
    const double div = divergence(i, p, p.velocity, c.reG, c.n0G, [](int) { return true; });
    source[i] = -(1.0 - gamma) * div / dt + gamma * (n[i] - c.n0G) / (c.n0G * dt * dt);
}

template <int D>
__global__ void correctKernel(ParticleView<D> p, MpsConstants c, CollisionParameters col, double dt, Vec<D>* uNew) {
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= p.n || p.kind[i] != fluidKind) return;
    uNew[i] = p.velocity[i] + pressureAcceleration(i, p, c, true) * dt;
    uNew[i] = collisionVelocity(i, p, col);
    (void)ppeCoefficient<D>(c.l0, p.rho[i], p.rho[i], c);
    (void)laplacian(i, p, p.pressure, c.reL, c.n0L, c.lambdaL, [](int) { return true; });
    (void)gradient(i, p, p.pressure, c.reG, c.n0G, [](int) { return true; });
}

// The multiphase per-particle passes: density smoothing (Eq. 3) and the four curvature passes with the CSF force.
template <int D>
__global__ void multiphaseKernel(ParticleView<D> p, const double* phaseRho, SurfaceTensionTable table,
                                 SurfaceTensionParameters sp, double* fractions, Vec<D>* normal, char* transition,
                                 double* raw, double* kappa, double* rho, Vec<D>* accel) {
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= p.n || p.kind[i] != fluidKind) return;
    rho[i] = smoothedDensity(i, p, phaseRho, sp.re, sp.n0);
    smoothedPhaseFractions(i, p, sp.rs, table.phases, fractions);
    contourNormal(i, p, fractions, table.phases, sp.rFit, sp.minGradient, normal);
    transition[i] = inTransitionRegion(i, p, table, sp.re);
    raw[i] = contourCurvature(i, p, normal, sp.rFit);
    kappa[i] = averagedCurvature(i, p, transition, raw, sp.rFit);
    accel[i] = surfaceTensionAcceleration(i, p, phaseRho, kappa[i], table, sp);
}

template __global__ void multiphaseKernel<2>(ParticleView<2>, const double*, SurfaceTensionTable, SurfaceTensionParameters,
                                             double*, Vec<2>*, char*, double*, double*, double*, Vec<2>*);
template __global__ void multiphaseKernel<3>(ParticleView<3>, const double*, SurfaceTensionTable, SurfaceTensionParameters,
                                             double*, Vec<3>*, char*, double*, double*, double*, Vec<3>*);
template __global__ void predictKernel<2>(ParticleView<2>, MpsConstants, BoxWalls<2>, Vec<2>, double, Vec<2>*);
template __global__ void predictKernel<3>(ParticleView<3>, MpsConstants, BoxWalls<3>, Vec<3>, double, Vec<3>*);
template __global__ void sourceKernel<2>(ParticleView<2>, MpsConstants, FreeSurfaceCriterion, double, double, double*, char*, double*);
template __global__ void sourceKernel<3>(ParticleView<3>, MpsConstants, FreeSurfaceCriterion, double, double, double*, char*, double*);
template __global__ void correctKernel<2>(ParticleView<2>, MpsConstants, CollisionParameters, double, Vec<2>*);
template __global__ void correctKernel<3>(ParticleView<3>, MpsConstants, CollisionParameters, double, Vec<3>*);

} // namespace mmps::cuda
