// Viscous acceleration of a fluid particle with the interparticle viscosity of Eq. (4).
#pragma once
#include "operators/Kernel.hpp"
#include "operators/ParticleView.hpp"
#include "particles/ParticleSet.hpp"

namespace mmps {

// The viscosity of a pair (mpsSchemes viscosity.interfaceMean). harmonic: Eq. (4)'s 2 mu_i mu_j/(mu_i + mu_j), the
// series value, which carries the shear stress across a jump as two layers in series do (a liquid-gas pair at
// ratio 100 takes about twice the gas's viscosity). arithmetic: (mu_i + mu_j)/2, the value that a diffuse
// interface's mixture viscosity mu = alpha mu_l + (1 - alpha) mu_g gives half-way (interFoam; the level-set codes
// of Hysing et al. 2009 smooth mu likewise); not in the paper. Equal viscosities give mu either way.
enum class ViscosityMean : int { harmonic, arithmetic };

MMPS_HD double interparticleViscosity(double mi, double mj, ViscosityMean mean) {
    if (mean == ViscosityMean::arithmetic) return 0.5 * (mi + mj);
    return mi + mj > 0 ? 2.0 * mi * mj / (mi + mj) : 0.0;
}

// The pairs of Eq. (4) around fluid particle i: calls f(j, sign, a_ij) for every fluid neighbour j within re and
// every mirror image of one, with a_ij = 2D/(n0 lambda) mu_ij W(r_ij, r_e) (mu_ij of interparticleViscosity, the
// harmonic mean 2 mu_i mu_j/(mu_i + mu_j) of Eq. 4 unless viscosity.interfaceMean says otherwise) and sign[m] the
// factor of velocity component m of the image (1 for real neighbours). Walls and dummies do not enter; mirror
// particles replace them: every fluid particle j has a mirror across each nearby wall plane (and across pairs/
// triples of planes in corners) whose velocity is Eq. (22) (freeSlip: normal component reversed) or Eq. (23)
// (noSlip: whole velocity reversed), walls at rest. |x_i - mirror(x_j)| = |mirror(x_i) - x_j|, so the mirrors
// near i are found by searching around mirror(x_i), and a_ij of an image is symmetric in i and j.
template <int D, class F>
MMPS_HD void forEachViscousPair(int i, const ParticleView<D>& p, const MpsConstants& c, const BoxWalls<D>& walls,
                                ViscosityMean mean, F&& f) {
    const double re = c.reL;
    const double scale = 2.0 * D / (c.n0L * c.lambdaL);
    const Vec<D> xi = p.position[i];
    // Per axis, the walls within re: the lower (0), the upper (1), or both where the box is less than 2 re across
    // (each image must be there for the pairs to be mutual, which the implicit system's symmetry needs).
    // Only particles on the fluid side of a plane pair with images across it, on both sides of the pair: a particle
    // that has crossed a plane (collision pushes it back) would otherwise find images that its partners do not
    // find of it, and the implicit system would lose its symmetry.
    auto beyond = [&](const Vec<D>& x, int k, int side) { return side == 0 ? x[k] < walls.lower[k] : x[k] > walls.upper[k]; };
    bool nearWall[D][2];
    for (int k = 0; k < D; ++k)
        nearWall[k][0] = xi[k] - walls.lower[k] < re && !beyond(xi, k, 0),
        nearWall[k][1] = walls.upper[k] - xi[k] < re && !beyond(xi, k, 1);
    // Every combination of one image per axis (-1: none, 0: across the lower wall, 1: across the upper one); the
    // all-none one is the real neighbours, the others their mirrors. With one wall near per axis they come in the
    // order of the subsets of those walls (the sums' order, so the results, as before thin boxes were handled).
    int combinations = 1;
    for (int k = 0; k < D; ++k) combinations *= 3;
    for (int code = 0; code < combinations; ++code) {
        bool valid = true;
        Vec<D> xm = xi;
        double sign[D];
        int across[D];  // per axis the plane of this image (-1: none, 0 lower, 1 upper)
        for (int k = 0; k < D; ++k) sign[k] = 1.0, across[k] = -1;
        int rest = code;
        bool real = true;
        for (int k = 0; k < D && valid; ++k) {
            const int side = rest % 3 - 1;
            rest /= 3;
            across[k] = side;
            if (side < 0) continue;
            real = false;
            if (!nearWall[k][side]) { valid = false; break; }
            const double plane = side == 0 ? walls.lower[k] : walls.upper[k];
            xm[k] = 2.0 * plane - xm[k];
            // Reflection across the plane normal to k: component k is normal, the others tangential.
            for (int m = 0; m < D; ++m) sign[m] *= (m == k) ? -1.0 : walls.tangentialSign[k][side];
        }
        if (!valid) continue;
        auto pair = [&](int j, const Vec<D>&, double r) {
            if (p.kind[j] != fluidKind || (real && j == i)) return;
            if (!real)
                for (int k = 0; k < D; ++k)
                    if (across[k] >= 0 && beyond(p.position[j], k, across[k])) return;
            f(j, sign, scale * interparticleViscosity(p.mu[i], p.mu[j], mean) * kernelWeight(r, re));
        };
        if (real) p.forEachNeighbour(i, re, pair);  // the real neighbours: the neighbour list where there is one
        else p.grid.forEachNear(p.position, xm, re, pair);
    }
}

// Eq. (4): F^V_i / rho_i = 2D/(n0 lambda rho_i) sum_j mu_ij (u_j - u_i) W(r_ij, r_e), mu_ij the harmonic mean
// 2 mu_i mu_j/(mu_i + mu_j) (or the arithmetic one, interparticleViscosity), over the pairs of forEachViscousPair
// (real neighbours and mirror images).
template <int D>
MMPS_HD Vec<D> viscousAcceleration(int i, const ParticleView<D>& p, const MpsConstants& c, const BoxWalls<D>& walls,
                                   ViscosityMean mean) {
    const Vec<D> ui = p.velocity[i];
    Vec<D> sum = Vec<D>::zero();
    forEachViscousPair(i, p, c, walls, mean, [&](int j, const double* sign, double a) {
        Vec<D> uj = p.velocity[j];
        for (int m = 0; m < D; ++m) uj[m] *= sign[m];
        sum += (uj - ui) * a;
    });
    return sum * (1.0 / p.rho[i]);
}

} // namespace mmps
