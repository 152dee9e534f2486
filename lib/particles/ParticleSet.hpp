// Particle data as a structure of arrays: each field is one contiguous array, so that the same data
// feeds the OpenMP loops and (later) the CUDA kernels. Fields that only live during a step
// (number density, predicted velocity, ...) belong to the solver, not here.
#pragma once
#include "core/Vec.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace mmps {

// kind: what a particle is. Walls carry pressure; dummies only complete the number density.
enum Kind : int { fluidKind = 0, wallKind = 1, dummyKind = 2 };

// What mmpsGenerate made the particles from (field data of particles.vtu, carried by every later time): the
// solver checks it against the case's dictionaries, so that particles of another spacing, domain or phase list
// are not run with them. spacing 0: not recorded (a file from before 2026-12-21, or written by hand).
struct GenerationStamp {
    double spacing = 0;
    std::vector<double> domainMin, domainMax;
    int wallLayers = 0;               // one wall layer plus the dummy layers
    std::vector<std::string> phases;  // constant/physicalProperties phase names, in order (a particle's phase index)
};

template <int D>
struct ParticleSet {
    std::vector<Vec<D>> position;
    std::vector<Vec<D>> velocity;
    std::vector<double> pressure;
    std::vector<std::int64_t> id;  // stable across reordering and restarts
    std::vector<int> phase;        // index into physicalProperties phases; -1 for wall and dummy
    std::vector<int> kind;
    // Pressure at which a particle of a compressible phase is unstressed (compressibility.restState:
    // equilibrium); empty when the case does not use it.
    std::vector<double> restPressure;
    // The last step's pressure acceleration -(1/rho) grad P (Eq. 12), which the next implicit viscous solve
    // carries (mpsSchemes viscosity.pressurePredictor); empty when the case does not use it.
    std::vector<Vec<D>> pressureAcceleration;
    // The PPE's last two solutions, x^n and x^(n-1), from which CG's start is extrapolated (mpsSolution
    // pressure.initialGuess: extrapolated); empty otherwise. Kept for restarts.
    std::vector<double> ppeSolution, ppeSolutionBefore;
    GenerationStamp generated;

    std::size_t size() const { return position.size(); }

    void add(const Vec<D>& x, const Vec<D>& u, int phaseIndex, int kindValue) {
        id.push_back(std::int64_t(position.size()));
        position.push_back(x);
        velocity.push_back(u);
        pressure.push_back(0.0);
        phase.push_back(phaseIndex);
        kind.push_back(kindValue);
    }

    void resize(std::size_t n) {
        position.resize(n), velocity.resize(n), pressure.resize(n), id.resize(n), phase.resize(n), kind.resize(n);
    }

    // Apply a permutation: new[i] = old[order[i]].
    void reorder(const std::vector<int>& order) {
        permute(position, order), permute(velocity, order), permute(pressure, order);
        permute(id, order), permute(phase, order), permute(kind, order);
        if (!restPressure.empty()) permute(restPressure, order);
        if (!pressureAcceleration.empty()) permute(pressureAcceleration, order);
        if (!ppeSolution.empty()) permute(ppeSolution, order);
        if (!ppeSolutionBefore.empty()) permute(ppeSolutionBefore, order);
    }

    std::size_t count(int kindValue) const {
        std::size_t c = 0;
        for (int k : kind) c += (k == kindValue);
        return c;
    }

private:
    template <class T>
    static void permute(std::vector<T>& v, const std::vector<int>& order) {
        std::vector<T> out(v.size());
        for (std::size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
        v.swap(out);
    }
};

} // namespace mmps
