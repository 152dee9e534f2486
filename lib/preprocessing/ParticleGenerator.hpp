// Fills a case with particles from system/generateDict: a square/cubic lattice of spacing l0 inside
// the domain box, regions assigning phases and velocities (later regions override earlier ones),
// and wall plus dummy layers on every side of the box.
#pragma once
#include "caseIO/CaseSettings.hpp"
#include "particles/ParticleSet.hpp"

namespace mmps {

// The lattice box actually used: the lower corner as given, each extent rounded to whole spacings.
struct LatticeBox {
    int dimension = 2;
    double spacing = 0;
    double lower[3] = {0, 0, 0}, upper[3] = {0, 0, 0};
    int cells[3] = {1, 1, 1};  // fluid lattice sites per axis
    int wallLayers = 0;        // one wall layer plus the dummy layers
};

// Wall layers: one layer of wall particles (they carry pressure) plus dummy layers so that every wall
// particle has the full number-density support of radius reGradient.
LatticeBox latticeBox(const GenerateSettings& g, const SchemeSettings& s);

// The settings with domain.max where the lattice ends: each extent rounded to whole spacings from domain.min, as
// mmpsGenerate fills it (and warns). What the post-processing's layered states and bins must span.
GenerateSettings filledDomain(const GenerateSettings& g);

template <int D>
ParticleSet<D> generateParticles(const GenerateSettings& g, const LatticeBox& box);

// generateParticles with the generator's input checks, stamped with the dictionaries: an InputError where the
// lattice would not fit this machine's memory, where no fluid particle results, or where a region that is not
// empty holds no lattice site; warnings (stdout) for a domain extent that is not a whole number of spacings and for
// regions the spacing resolves poorly. What mmpsGenerate writes, and what mmpsSolver -checkDictionaries checks
// before Allrun's cleanCase removes any result.
template <int D>
ParticleSet<D> generateCheckedParticles(const GenerateSettings& g, const SchemeSettings& s, const PhysicalProperties& phys);

// The region's own area (2D) or volume (3D), within its shape's bounds (regions lie inside the domain).
double regionVolume(const Region& r, int dimension);

// What particles generated from these dictionaries record of them (ParticleSet::generated).
GenerationStamp generationStamp(const GenerateSettings& g, const LatticeBox& box, const PhysicalProperties& phys);

// Particles read from `file` (a time directory's particles.vtu) against the case's dictionaries: an InputError
// naming the file and what differs when they were generated with another spacing, domain, phase list or too few
// wall layers for the kernel radius, or when a particle lies outside the domain and its wall layers.
template <int D>
void checkParticlesMatchCase(const ParticleSet<D>& ps, const GenerateSettings& g, const SchemeSettings& s,
                             const PhysicalProperties& phys, const std::string& file);

// The part of that check the post-processing utilities need (they read no mpsSchemes): the phase list the
// particles were generated with against constant/physicalProperties, and every fluid particle's phase index within
// it. A particle's phase indexes the phase list, so a removed or reordered phase would otherwise be read out of
// bounds or as another phase.
template <int D>
void checkParticlePhases(const ParticleSet<D>& ps, const PhysicalProperties& phys, const std::string& file);
// The post-processing utilities' read of a time directory: caseDir/timeDir/particles.vtu, phases checked as above.
template <int D>
ParticleSet<D> readCaseParticles(const std::string& caseDir, const std::string& timeDir, const PhysicalProperties& phys);

} // namespace mmps
