#include "postProcessing/FieldAnalysis.hpp"

#include "neighbours/CellGrid.hpp"
#include "operators/Kernel.hpp"
#include "postProcessing/FunctionObjects.hpp"
#include "preprocessing/ParticleGenerator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace mmps {

namespace {
const double nan = std::numeric_limits<double>::quiet_NaN();

// A cell grid over every particle (and the given points), cells of at least `radius`.
template <int D>
std::unique_ptr<CellGrid<D>> gridAround(const ParticleSet<D>& ps, double radius, const std::vector<Vec<D>>& points = {}) {
    Vec<D> lo, hi;
    for (int k = 0; k < D; ++k) lo[k] = 1e300, hi[k] = -1e300;
    auto include = [&](const Vec<D>& x) {
        for (int k = 0; k < D; ++k) lo[k] = std::min(lo[k], x[k]), hi[k] = std::max(hi[k], x[k]);
    };
    for (const auto& x : ps.position) include(x);
    for (const auto& x : points) include(x);
    for (int k = 0; k < D; ++k) lo[k] -= radius, hi[k] += radius;
    auto grid = std::make_unique<CellGrid<D>>(lo, hi, radius);
    grid->build(ps.position);
    return grid;
}

// The stacked, fully separated state: phases by decreasing density from the bottom of the domain.
struct Layer {
    double rho, bottom, top;
};
template <int D>
std::vector<Layer> separatedLayers(const ParticleSet<D>& ps, const PhysicalProperties& phys, const GenerateSettings& g,
                                   const Vec<D>& up, double& reference, double& section) {
    const GenerateSettings filled = filledDomain(g);  // the domain the lattice fills, extents in whole spacings
    double volume = 1, extent = 0;
    reference = 0;
    for (int k = 0; k < D; ++k) {
        const double lo = g.domainMin[k], hi = filled.domainMax[k];
        volume *= hi - lo;
        extent += std::abs(up[k]) * (hi - lo);
        reference += up[k] > 0 ? up[k] * lo : up[k] * hi;  // the lowest corner along up
    }
    section = volume / extent;
    std::vector<double> phaseVolume(phys.phases.size(), 0.0);
    const double cell = std::pow(g.spacing, D);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == fluidKind) phaseVolume[ps.phase[i]] += cell;
    std::vector<int> order(phys.phases.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return phys.phases[a].rho > phys.phases[b].rho; });
    std::vector<Layer> layers;
    double h = 0;
    for (int k : order) {
        if (phaseVolume[k] <= 0) continue;
        const double H = phaseVolume[k] / section;
        layers.push_back({phys.phases[k].rho, h, h + H});
        h += H;
    }
    return layers;
}
} // namespace

template <int D>
std::vector<PressureJump> pressureJumps(const ParticleSet<D>& ps, const std::vector<Bubble<D>>& bubbles,
                                        const PhysicalProperties& phys, int phase, double l0, double band) {
    const int n = int(ps.size());
    const double cut = band * l0;
    const auto grid = gridAround(ps, cut);
    const CellGridView<D> v = grid->view();
    // Particles within band l0 of another phase or kind: the transition region, left out of both means.
    std::vector<char> nearInterface(n, 0);
    for (int i = 0; i < n; ++i) {
        if (ps.kind[i] != fluidKind) continue;
        v.forEachNear(ps.position.data(), ps.position[i], cut, [&](int j, const Vec<D>&, double) {
            if (ps.kind[j] != fluidKind || ps.phase[j] != ps.phase[i]) nearInterface[i] = 1;
        });
    }
    std::unordered_map<std::int64_t, int> index;
    for (int i = 0; i < n; ++i) index[ps.id[i]] = i;
    std::vector<PressureJump> out;
    for (const Bubble<D>& b : bubbles) {
        PressureJump r;
        r.bubble = b.label;
        // R from the volume the particles carry, N l0^D (the reference's definition; the smoothed contour's
        // area runs about 2 % larger at R = 9 l0).
        const double volume = b.particles * std::pow(l0, D);
        r.radius = D == 2 ? std::sqrt(volume / M_PI) : std::cbrt(3 * volume / (4 * M_PI));
        // Each particle's pressure less its phase's hydrostatic head from the centroid, rho g . (x - x_c): both
        // means then refer to the centroid's height, also where the outer shell is cut by a wall or a surface and
        // its particles' mean height is not the centroid's (a bubble near the floor: +280 % without it).
        auto atCentroid = [&](int i) {
            double head = 0;
            for (int k = 0; k < D && k < int(phys.gravity.size()); ++k) head += phys.gravity[k] * (ps.position[i][k] - b.centroid[k]);
            return ps.pressure[i] - phys.phases[ps.phase[i]].rho * head;
        };
        double in = 0, outside = 0;
        for (std::int64_t id : b.ids) {
            const int i = index.at(id);
            if (!nearInterface[i]) in += atCentroid(i), ++r.inside;
        }
        std::map<int, int> shellPhases;
        const double r0 = r.radius + cut, r1 = 2 * r.radius + cut;
        for (int i = 0; i < n; ++i) {
            if (ps.kind[i] != fluidKind || ps.phase[i] == phase || nearInterface[i]) continue;
            const double d = std::sqrt(norm2(ps.position[i] - b.centroid));
            if (d > r0 && d <= r1) outside += atCentroid(i), ++r.outside, ++shellPhases[ps.phase[i]];
        }
        r.pInside = r.inside ? in / r.inside : nan;
        r.pOutside = r.outside ? outside / r.outside : nan;
        r.jump = r.pInside - r.pOutside;
        int other = -1, most = 0;
        for (const auto& [k, count] : shellPhases)
            if (count > most) other = k, most = count;
        if (other < 0) {  // no shell particle (a coarse or crowded scene): the phase's one pair, if it has one
            int pairs = 0;
            for (const SurfaceTensionPair& st : phys.surfaceTension)
                if (st.phaseA == phase || st.phaseB == phase) other = st.phaseA == phase ? st.phaseB : st.phaseA, ++pairs;
            if (pairs != 1) other = -1;
        }
        double sigma = 0;
        for (const SurfaceTensionPair& st : phys.surfaceTension)
            if ((st.phaseA == phase && st.phaseB == other) || (st.phaseB == phase && st.phaseA == other)) sigma = st.sigma;
        // Laplace's jump, Eqs. (24)-(25): sigma / R in 2D, 2 sigma / R in 3D
        r.theory = r.radius > 0 && other >= 0 ? (D - 1) * sigma / r.radius : nan;  // no other phase known: no theory
        out.push_back(r);
    }
    return out;
}

const char* pressureJumpCsvHeader() { return "time,p_inside,p_outside,jump,theory,bubble,radius,inside,outside"; }

std::string pressureJumpCsvRows(double t, const std::vector<PressureJump>& jumps) {
    std::ostringstream out;
    out.precision(10);
    for (const PressureJump& j : jumps)
        out << t << ',' << j.pInside << ',' << j.pOutside << ',' << j.jump << ',' << j.theory << ',' << j.bubble << ','
            << j.radius << ',' << j.inside << ',' << j.outside << '\n';
    return out.str();
}

const char* energyCsvHeader() { return "time,kinetic,potential,mechanical,lowest,dissipation_rate_percent"; }

// Eq. (27): R_ED = (E_M - E_0) / (E_0 - E_lowest), in per cent.
// NaN where E_0 - E_lowest is below dissipationRateMinimumShare of |E_0| + |E_lowest|: a scene that starts
// separated and at rest has no energy to dissipate, and the ratio would be round-off over round-off.
double dissipationRatePercent(const MechanicalEnergy& e, double e0) {
    const double available = e0 - e.lowest;
    if (!(available > dissipationRateMinimumShare * (std::abs(e0) + std::abs(e.lowest)))) return nan;
    return 100 * (e.total - e0) / available;
}

std::string energyCsvRow(double t, const MechanicalEnergy& e, double e0) {
    std::ostringstream out;
    out.precision(12);
    out << t << ',' << e.kinetic << ',' << e.potential << ',' << e.total << ',' << e.lowest << ','
        << dissipationRatePercent(e, e0) << '\n';
    return out.str();
}

template <int D>
std::vector<std::string> sampledFieldNames(const PhysicalProperties& phys) {
    std::vector<std::string> names = {"pressure", "u", "v"};
    if (D == 3) names.push_back("w");
    names.push_back("density");
    for (const Phase& ph : phys.phases) names.push_back("alpha." + ph.name);
    return names;
}

template <int D>
std::string sampleCsvHeader(const PhysicalProperties& phys, bool alongLine) {
    std::string header = alongLine ? "time,distance,x,y" : "time,point,x,y";
    if (D == 3) header += ",z";
    for (const auto& n : sampledFieldNames<D>(phys)) header += "," + n;
    return header;
}

template <int D>
std::string sampleCsvRows(double t, const std::vector<double>& pointColumn, const std::vector<Vec<D>>& points,
                          const SampledFields<D>& fields) {
    std::ostringstream rows;
    rows.precision(10);
    for (std::size_t p = 0; p < points.size(); ++p) {
        rows << t << ',' << pointColumn[p];
        for (int k = 0; k < D; ++k) rows << ',' << points[p][k];
        for (double x : fields.values[p]) rows << ',' << x;
        rows << '\n';
    }
    return rows.str();
}

template <int D>
SampledFields<D> sampleFields(const ParticleSet<D>& ps, const PhysicalProperties& phys, const std::vector<Vec<D>>& points,
                              double re) {
    SampledFields<D> s;
    s.names = sampledFieldNames<D>(phys);
    const std::size_t fields = s.names.size();
    const auto grid = gridAround(ps, re, points);
    const CellGridView<D> v = grid->view();
    s.values.assign(points.size(), std::vector<double>(fields, 0.0));
    for (std::size_t p = 0; p < points.size(); ++p) {
        std::vector<double>& f = s.values[p];
        double sum = 0;
        v.forEachNear(ps.position.data(), points[p], re, [&](int j, const Vec<D>&, double r) {
            if (ps.kind[j] != fluidKind) return;
            // Eq. (9) as interpolation weight: finite at r = 0, so a point on a particle is no special case.
            const double w = kernelWeight(r, re);
            sum += w;
            f[0] += w * ps.pressure[j];
            for (int k = 0; k < D; ++k) f[1 + k] += w * ps.velocity[j][k];
            f[1 + D] += w * phys.phases[ps.phase[j]].rho;
            f[2 + D + ps.phase[j]] += w;
        });
        for (double& x : f) x = sum > 0 ? x / sum : nan;
    }
    return s;
}

template <int D>
MechanicalEnergy mechanicalEnergy(const ParticleSet<D>& ps, const PhysicalProperties& phys, const GenerateSettings& g) {
    MechanicalEnergy e;
    const Vec<D> up = upwardDirection<D>(phys);
    double gravity = 0;
    for (int k = 0; k < D; ++k) gravity += phys.gravity[k] * phys.gravity[k];
    gravity = std::sqrt(gravity);
    double reference = 0, section = 0;
    const std::vector<Layer> layers = separatedLayers(ps, phys, g, up, reference, section);
    const double cell = std::pow(g.spacing, D);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != fluidKind) continue;
        const double m = phys.phases[ps.phase[i]].rho * cell;
        e.kinetic += 0.5 * m * norm2(ps.velocity[i]);
        e.potential += m * gravity * (dot(ps.position[i], up) - reference);
    }
    e.total = e.kinetic + e.potential;
    // A layer [b, t] of density rho over the section A: rho g A (t^2 - b^2) / 2.
    for (const Layer& l : layers) e.lowest += l.rho * gravity * section * 0.5 * (l.top * l.top - l.bottom * l.bottom);
    return e;
}

template <int D>
DensityProfile densityProfile(const ParticleSet<D>& ps, const PhysicalProperties& phys, const GenerateSettings& g,
                              double bin) {
    DensityProfile p;
    const Vec<D> up = upwardDirection<D>(phys);
    double reference = 0, section = 0;
    const std::vector<Layer> layers = separatedLayers(ps, phys, g, up, reference, section);
    double extent = 0;
    const GenerateSettings filled = filledDomain(g);
    for (int k = 0; k < D; ++k) extent += std::abs(up[k]) * (filled.domainMax[k] - filled.domainMin[k]);
    const int bins = std::max(1, int(std::ceil(extent / bin - 1e-9)));
    std::vector<double> sum(bins, 0.0);
    p.particles.assign(bins, 0);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != fluidKind) continue;
        const int b = int(std::floor((dot(ps.position[i], up) - reference) / bin));
        if (b < 0 || b >= bins) continue;
        sum[b] += phys.phases[ps.phase[i]].rho, ++p.particles[b];
    }
    for (int b = 0; b < bins; ++b) {
        const double h = (b + 0.5) * bin;
        p.height.push_back(h);
        p.density.push_back(p.particles[b] ? sum[b] / p.particles[b] : nan);
        double rho = 0;
        for (const Layer& l : layers)
            if (h >= l.bottom && h < l.top) rho = l.rho;
        p.separated.push_back(rho);
    }
    return p;
}

template std::vector<PressureJump> pressureJumps(const ParticleSet<2>&, const std::vector<Bubble<2>>&, const PhysicalProperties&, int, double, double);
template std::vector<PressureJump> pressureJumps(const ParticleSet<3>&, const std::vector<Bubble<3>>&, const PhysicalProperties&, int, double, double);
template std::string sampleCsvHeader<2>(const PhysicalProperties&, bool);
template std::string sampleCsvHeader<3>(const PhysicalProperties&, bool);
template std::string sampleCsvRows(double, const std::vector<double>&, const std::vector<Vec<2>>&, const SampledFields<2>&);
template std::string sampleCsvRows(double, const std::vector<double>&, const std::vector<Vec<3>>&, const SampledFields<3>&);
template SampledFields<2> sampleFields(const ParticleSet<2>&, const PhysicalProperties&, const std::vector<Vec<2>>&, double);
template SampledFields<3> sampleFields(const ParticleSet<3>&, const PhysicalProperties&, const std::vector<Vec<3>>&, double);
template MechanicalEnergy mechanicalEnergy(const ParticleSet<2>&, const PhysicalProperties&, const GenerateSettings&);
template MechanicalEnergy mechanicalEnergy(const ParticleSet<3>&, const PhysicalProperties&, const GenerateSettings&);
template DensityProfile densityProfile(const ParticleSet<2>&, const PhysicalProperties&, const GenerateSettings&, double);
template DensityProfile densityProfile(const ParticleSet<3>&, const PhysicalProperties&, const GenerateSettings&, double);

} // namespace mmps
