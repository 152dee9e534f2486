// Particle files of the output contract: T/particles.vtu (VTK XML, binary, Float64 points, z = 0 in 2D)
// and the particles.pvd collection at the case root. Writes are atomic (temporary name, then rename).
#pragma once
#include "particles/ParticleSet.hpp"

#include <map>
#include <string>
#include <vector>

namespace mmps {

// OpenFOAM-like time directory name: 0, 0.05, 1.25, 1e-05, with the digits of setTimePrecision (6 unless a run
// needs more), or with the digits given.
std::string timeName(double t);
std::string timeName(double t, int digits);
// The significant digits (6 at least) that give the last two write times before endTime different names, so that
// no write overwrites the one before (writeInterval 1e-5 at t = 100 needs 7); as OpenFOAM raises its timePrecision.
int timePrecision(double endTime, double writeInterval);
// The digits of timeName(t) from now on (the solver's, at its start and after a controlDict edit).
void setTimePrecision(int digits);

// Optional extra point arrays (e.g. numberDensity, freeSurface) written beside the contract's fields.
using ExtraFields = std::map<std::string, const std::vector<double>*>;

template <int D>
void writeParticles(const std::string& file, const ParticleSet<D>& particles, double time,
                    const ExtraFields& extra = {});

// Reads a particles.vtu; a missing, truncated or inconsistent file is an InputError naming it.
template <int D>
ParticleSet<D> readParticles(const std::string& file, double* time = nullptr);

// Rewrites dir/<stem of file>.pvd listing every time directory of dir that holds `file`: a case's particles.pvd,
// or a bubbles function's <folder>/interface.pvd over its <time>/interface.vtp.
void writePvd(const std::string& dir, const std::string& file = "particles.vtu");

// The time directories of dir that hold `file` (a case's written times), sorted by time (name, value).
std::vector<std::pair<std::string, double>> listTimes(const std::string& dir, const std::string& file = "particles.vtu");

// Time directory names for a message: "0.05 ... 1" for several (first and last), the name for one.
std::string timeRangeText(const std::vector<std::string>& names);

// The times a post-processing app works on, from its -time option: "" (all), "latestTime", a comma list
// ("0,0.5,1") or a range "a:b" (either end may be left out). No match is an InputError naming the option.
std::vector<std::pair<std::string, double>> selectTimes(const std::string& caseDir, const std::string& spec);

} // namespace mmps
