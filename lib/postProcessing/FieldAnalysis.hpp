// Post-processing of particle fields: pressure jumps across bubbles and droplets (mmpsPressureJump), kernel-
// interpolated samples (mmpsSample), mechanical energy and the dissipation rate of Eq. (27) (mmpsEnergy), and the
// horizontally averaged density profile (mmpsDensityProfile). Each works on one ParticleSet, for the utilities
// and function objects alike.
#pragma once
#include "caseIO/CaseSettings.hpp"
#include "particles/ParticleSet.hpp"
#include "postProcessing/BubbleAnalysis.hpp"

#include <string>
#include <vector>

namespace mmps {

// The pressure jump across one bubble or droplet. p_inside: mean pressure of its particles farther than
// band l0 from every particle of another phase or kind (walls); p_outside: the same for the particles of the
// other fluid phases in the shell R + band l0 < |x - centroid| <= 2 R + band l0 (R the equivalent radius),
// which averages out a hydrostatic gradient. theory: Laplace, sigma/R (2D) or 2 sigma/R (3D), with R the radius
// of the volume its particles carry (N l0^D) and sigma of the pair (bubble phase, most common phase of the shell).
// Meaningful for bubbles and droplets near rest: around a rising bubble the shell also averages the dynamic
// pressure of the flow.
struct PressureJump {
    int bubble = -1;
    double radius = 0, pInside = 0, pOutside = 0, jump = 0, theory = 0;
    int inside = 0, outside = 0;  // particles averaged (0: NaN mean)
};
template <int D>
std::vector<PressureJump> pressureJumps(const ParticleSet<D>& ps, const std::vector<Bubble<D>>& bubbles,
                                        const PhysicalProperties& phys, int phase, double l0, double band);

// pressureJump.csv of mmpsPressureJump and the pressureJump function object.
const char* pressureJumpCsvHeader();
std::string pressureJumpCsvRows(double t, const std::vector<PressureJump>& jumps);

// Fields at points, interpolated from the fluid particles with the MPS kernel of Eq. (9) (a Shepard mean,
// sum w f / sum w, within radius re): NaN where no fluid particle is within re.
// Fields: pressure, u, v(, w), density (the phase density), and alpha.<phase> (the volume fraction of a phase).
template <int D>
struct SampledFields {
    std::vector<std::string> names;
    std::vector<std::vector<double>> values;  // values[point][field]
};
template <int D>
SampledFields<D> sampleFields(const ParticleSet<D>& ps, const PhysicalProperties& phys, const std::vector<Vec<D>>& points,
                              double re);
// The sampled fields' names (pressure, u, v(, w), density, alpha.<phase>), and the CSV of mmpsSample and the probes
// function object: time,point,x,y(,z),<fields> at points (`point` the index; `distance` along a line instead).
template <int D>
std::vector<std::string> sampledFieldNames(const PhysicalProperties& phys);
template <int D>
std::string sampleCsvHeader(const PhysicalProperties& phys, bool alongLine);
template <int D>
std::string sampleCsvRows(double t, const std::vector<double>& pointColumn, const std::vector<Vec<D>>& points,
                          const SampledFields<D>& fields);

// Mechanical energy of the fluid, m_i = rho_phase l0^D: kinetic sum m |u|^2 / 2, potential sum m |g| h with h the
// height along -g above the domain's lower side. lowest: the phases perfectly separated and at rest, stacked by
// density across the domain's section from the bottom, their volumes N_k l0^D (paper Eq. 27, E_lowest).
struct MechanicalEnergy {
    double kinetic = 0, potential = 0, total = 0, lowest = 0;
};
// energy.csv of mmpsEnergy and the energy function object; e0: E_M at the first time (R_ED, Eq. 27).
const char* energyCsvHeader();
// The least E_0 - E_lowest, as a share of |E_0| + |E_lowest|, for which R_ED (Eq. 27) is defined.
inline constexpr double dissipationRateMinimumShare = 1e-4;
double dissipationRatePercent(const MechanicalEnergy& e, double e0);
std::string energyCsvRow(double t, const MechanicalEnergy& e, double e0);

template <int D>
MechanicalEnergy mechanicalEnergy(const ParticleSet<D>& ps, const PhysicalProperties& phys, const GenerateSettings& g);

// Mean phase density of the fluid particles in horizontal slabs of width `bin` along -g from the domain's lower
// side, and the fully separated profile (the stacking of mechanicalEnergy's lowest state) at the same heights.
struct DensityProfile {
    std::vector<double> height, density, separated;
    std::vector<int> particles;
};
template <int D>
DensityProfile densityProfile(const ParticleSet<D>& ps, const PhysicalProperties& phys, const GenerateSettings& g,
                              double bin);

} // namespace mmps
