#include "preprocessing/ParticleGenerator.hpp"

#include "caseIO/Dictionary.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "output/ParticleIO.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <unistd.h>

namespace mmps {

namespace {
int cellsAlong(const GenerateSettings& g, int k) {
    return std::max(1, int(std::lround((g.domainMax[k] - g.domainMin[k]) / g.spacing)));
}
} // namespace

GenerateSettings filledDomain(const GenerateSettings& g) {
    GenerateSettings f = g;
    for (int k = 0; k < g.dimension; ++k) f.domainMax[k] = g.domainMin[k] + cellsAlong(g, k) * g.spacing;
    return f;
}

LatticeBox latticeBox(const GenerateSettings& g, const SchemeSettings& s) {
    LatticeBox b;
    b.dimension = g.dimension;
    b.spacing = g.spacing;
    for (int k = 0; k < g.dimension; ++k) {
        b.cells[k] = cellsAlong(g, k);
        b.lower[k] = g.domainMin[k];
        b.upper[k] = g.domainMin[k] + b.cells[k] * g.spacing;
    }
    const int dummies = std::max(1, int(std::ceil(s.reGradient - 1e-9)) - 1);
    b.wallLayers = 1 + dummies;
    return b;
}

namespace {

template <int D>
bool inside(const Region& r, const Vec<D>& x) {
    if (r.type == "box") {
        for (int k = 0; k < D; ++k)
            if (x[k] < r.min[k] || x[k] > r.max[k]) return false;
        return true;
    }
    if (r.type == "circle" || r.type == "sphere") {
        double d2 = 0;
        for (int k = 0; k < D; ++k) d2 += (x[k] - r.centre[k]) * (x[k] - r.centre[k]);
        return d2 <= r.radius * r.radius;
    }
    if (r.type == "ellipse" || r.type == "ellipsoid") {
        double q = 0;
        for (int k = 0; k < D; ++k) q += (x[k] - r.centre[k]) * (x[k] - r.centre[k]) / (r.semiAxes[k] * r.semiAxes[k]);
        return q <= 1;
    }
    if (r.type == "polygon") {  // 2D: the even-odd rule, a ray from x along +x crossing the edges
        bool in = false;
        const std::size_t nv = r.vertices.size();
        for (std::size_t a = 0, b = nv - 1; a < nv; b = a++) {
            const auto &pa = r.vertices[a], &pb = r.vertices[b];
            if ((pa[1] > x[1]) != (pb[1] > x[1]) &&
                x[0] < pa[0] + (x[1] - pa[1]) * (pb[0] - pa[0]) / (pb[1] - pa[1]))
                in = !in;
        }
        return in;
    }
    // cylinder (3D only): projection on the axis within [0, 1], distance to the axis within the radius
    if constexpr (D == 3) {
        double len2 = 0, t = 0;
        for (int k = 0; k < 3; ++k) len2 += r.axis[k] * r.axis[k], t += (x[k] - r.base[k]) * r.axis[k];
        t /= len2;
        if (t < 0 || t > 1) return false;
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
            const double e = x[k] - r.base[k] - t * r.axis[k];
            d2 += e * e;
        }
        return d2 <= r.radius * r.radius;
    }
    return false;
}

// Taylor-Green vortices in cells of side L from the box's min corner: in 2D u = U sin(kx) cos(ky),
// v = -U cos(kx) sin(ky), k = pi / L, divergence-free and an exact decaying Navier-Stokes solution
// (U exp(-2 nu k^2 t)) that also meets free-slip walls on the cell edges; in 3D the classical initial field
// u = U sin(kx) cos(ky) cos(kz), v = -U cos(kx) sin(ky) cos(kz), w = 0 (divergence-free, not a steady mode).
template <int D>
void addTaylorGreen(const Region& r, const Vec<D>& x, Vec<D>& u) {
    const double k = M_PI / r.taylorGreenCell, U = r.taylorGreenAmplitude;
    const double X = k * (x[0] - r.min[0]), Y = k * (x[1] - r.min[1]);
    const double Z = D == 3 ? std::cos(k * (x[D - 1] - r.min[D - 1])) : 1.0;
    u[0] += U * std::sin(X) * std::cos(Y) * Z;
    u[1] -= U * std::cos(X) * std::sin(Y) * Z;
}

} // namespace

template <int D>
ParticleSet<D> generateParticles(const GenerateSettings& g, const LatticeBox& box) {
    ParticleSet<D> ps;
    const double l0 = box.spacing;
    const int m = box.wallLayers;
    std::mt19937 jitterEngine{static_cast<std::uint32_t>(g.jitterSeed)};
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int k = 0; k < D; ++k) lo[k] = -m, hi[k] = box.cells[k] + m;
    for (int c = lo[2]; c < hi[2]; ++c)
        for (int b = lo[1]; b < hi[1]; ++b)
            for (int a = lo[0]; a < hi[0]; ++a) {
                const int idx[3] = {a, b, c};
                Vec<D> x;
                int layer = -1;  // wall layer (0 wall, >0 dummy), -1 inside the box
                for (int k = 0; k < D; ++k) {
                    x[k] = box.lower[k] + (idx[k] + 0.5) * l0;
                    const int depth = idx[k] < 0 ? -idx[k] - 1 : (idx[k] >= box.cells[k] ? idx[k] - box.cells[k] : -1);
                    layer = std::max(layer, depth);
                }
                if (layer >= 0) {
                    ps.add(x, Vec<D>::zero(), -1, layer == 0 ? wallKind : dummyKind);
                    continue;
                }
                const Region* owner = nullptr;
                for (const Region& r : g.regions)
                    if (inside<D>(r, x)) owner = &r;  // later regions override earlier ones
                if (!owner || owner->empty) continue;
                Vec<D> u;
                for (int k = 0; k < D; ++k) u[k] = owner->velocity[k];
                if (owner->taylorGreenAmplitude != 0) addTaylorGreen<D>(*owner, x, u);
                if (g.jitter > 0)  // after the region test, so that jitter does not change which particles exist
                    for (int k = 0; k < D; ++k) x[k] += g.jitter * l0 * unit(jitterEngine);
                ps.add(x, u, owner->phase, fluidKind);
            }
    return ps;
}

double regionVolume(const Region& r, int dimension) {
    if (r.type == "box") {
        double v = 1;
        for (int k = 0; k < dimension; ++k) v *= r.max[k] - r.min[k];
        return v;
    }
    if (r.type == "circle") return M_PI * r.radius * r.radius;
    if (r.type == "sphere") return 4.0 / 3.0 * M_PI * r.radius * r.radius * r.radius;
    if (r.type == "ellipse") return M_PI * r.semiAxes[0] * r.semiAxes[1];
    if (r.type == "ellipsoid") return 4.0 / 3.0 * M_PI * r.semiAxes[0] * r.semiAxes[1] * r.semiAxes[2];
    if (r.type == "cylinder") {
        double len2 = 0;
        for (double a : r.axis) len2 += a * a;
        return M_PI * r.radius * r.radius * std::sqrt(len2);
    }
    if (r.type == "polygon") {  // the shoelace formula
        double area2 = 0;
        for (std::size_t v = 0; v < r.vertices.size(); ++v) {
            const auto &a = r.vertices[v], &b = r.vertices[(v + 1) % r.vertices.size()];
            area2 += a[0] * b[1] - b[0] * a[1];
        }
        return 0.5 * std::abs(area2);
    }
    return 0;
}

GenerationStamp generationStamp(const GenerateSettings& g, const LatticeBox& box, const PhysicalProperties& phys) {
    GenerationStamp st;
    st.spacing = g.spacing;
    st.domainMin = g.domainMin, st.domainMax = g.domainMax;
    st.wallLayers = box.wallLayers;
    for (const Phase& p : phys.phases) st.phases.push_back(p.name);
    return st;
}

namespace {
std::string listText(const std::vector<double>& v) {
    std::string t = "[";
    for (std::size_t k = 0; k < v.size(); ++k) t += (k ? ", " : "") + formatNumber(v[k]);
    return t + "]";
}
std::string listText(const std::vector<std::string>& v) {
    std::string t = "[";
    for (std::size_t k = 0; k < v.size(); ++k) t += (k ? ", " : "") + v[k];
    return t + "]";
}
} // namespace

template <int D>
void checkParticlesMatchCase(const ParticleSet<D>& ps, const GenerateSettings& g, const SchemeSettings& s,
                             const PhysicalProperties& phys, const std::string& file) {
    const LatticeBox box = latticeBox(g, s);
    const GenerationStamp want = generationStamp(g, box, phys);
    const GenerationStamp& have = ps.generated;
    const std::string again = "; run mmpsGenerate again (it replaces 0/), or set the dictionary back";
    if (have.spacing > 0) {
        const double tol = 1e-9 * g.spacing;
        if (std::abs(have.spacing - want.spacing) > tol)
            throw InputError(file, "spacing", 0, "the particles were generated with spacing " + formatNumber(have.spacing) +
                                                     ", but system/generateDict has spacing " + formatNumber(want.spacing) + again);
        bool sameDomain = have.domainMin.size() == want.domainMin.size() && have.domainMax.size() == want.domainMax.size();
        for (std::size_t k = 0; sameDomain && k < want.domainMin.size(); ++k)
            sameDomain = std::abs(have.domainMin[k] - want.domainMin[k]) <= tol && std::abs(have.domainMax[k] - want.domainMax[k]) <= tol;
        if (!sameDomain)
            throw InputError(file, "domain", 0, "the particles were generated in the domain " + listText(have.domainMin) +
                                                    " to " + listText(have.domainMax) + ", but system/generateDict has " +
                                                    listText(want.domainMin) + " to " + listText(want.domainMax) + again);
        if (have.wallLayers < want.wallLayers)
            throw InputError(file, "wallLayers", 0, "the particles have " + std::to_string(have.wallLayers) +
                                                        " wall layers, but system/mpsSchemes reGradient " +
                                                        formatNumber(s.reGradient) + " needs " + std::to_string(want.wallLayers) +
                                                        " for a full number density at the walls" + again);
    }
    checkParticlePhases(ps, phys, file);
    // The neighbour grid's extent: the box, its wall layers and one spacing of margin (SemiImplicitSolver).
    const double margin = (box.wallLayers + 1) * g.spacing;
    for (std::size_t i = 0; i < ps.size(); ++i)
        for (int k = 0; k < D; ++k)
            if (!(ps.position[i][k] >= box.lower[k] - margin && ps.position[i][k] <= box.upper[k] + margin)) {
                std::string at;
                for (int m = 0; m < D; ++m) at += (m ? ", " : "") + formatNumber(ps.position[i][m]);
                throw InputError(file, "Points", 0, "particle id " + std::to_string(ps.id[i]) + " at (" + at +
                                                        ") lies outside the domain and its wall layers (" + "xyz"[k] +
                                                        " from " + formatNumber(box.lower[k] - margin) + " to " +
                                                        formatNumber(box.upper[k] + margin) + ") of system/generateDict; "
                                                        "the file is not this case's or was edited: run mmpsGenerate again");
            }
}

template <int D>
void checkParticlePhases(const ParticleSet<D>& ps, const PhysicalProperties& phys, const std::string& file) {
    std::vector<std::string> names;
    for (const Phase& p : phys.phases) names.push_back(p.name);
    const std::string again = "; run mmpsGenerate again (it replaces 0/), or set the dictionary back";
    if (ps.generated.spacing > 0 && ps.generated.phases != names)
        throw InputError(file, "phaseNames", 0, "the particles were generated with the phases " + listText(ps.generated.phases) +
                                                    " (a particle's phase is its index there), but constant/physicalProperties "
                                                    "has " + listText(names) + again);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == fluidKind && (ps.phase[i] < 0 || ps.phase[i] >= int(names.size())))
            throw InputError(file, "phase", 0, "fluid particle id " + std::to_string(ps.id[i]) + " has phase " +
                                                   std::to_string(ps.phase[i]) + ", but constant/physicalProperties lists " +
                                                   std::to_string(names.size()) + " phases " + listText(names) + again);
}

template <int D>
ParticleSet<D> readCaseParticles(const std::string& caseDir, const std::string& timeDir, const PhysicalProperties& phys) {
    ParticleSet<D> ps = readParticles<D>((std::filesystem::path(caseDir) / timeDir / "particles.vtu").string());
    checkParticlePhases(ps, phys, timeDir + "/particles.vtu");
    return ps;
}

template ParticleSet<2> readCaseParticles<2>(const std::string&, const std::string&, const PhysicalProperties&);
template ParticleSet<3> readCaseParticles<3>(const std::string&, const std::string&, const PhysicalProperties&);
template void checkParticlePhases<2>(const ParticleSet<2>&, const PhysicalProperties&, const std::string&);
template void checkParticlePhases<3>(const ParticleSet<3>&, const PhysicalProperties&, const std::string&);
template void checkParticlesMatchCase<2>(const ParticleSet<2>&, const GenerateSettings&, const SchemeSettings&,
                                         const PhysicalProperties&, const std::string&);
template void checkParticlesMatchCase<3>(const ParticleSet<3>&, const GenerateSettings&, const SchemeSettings&,
                                         const PhysicalProperties&, const std::string&);
// The lattice's sites (walls included) against the int indices and this machine's memory, before any allocation:
// a spacing typed too small otherwise ends in std::bad_alloc, or in swapping, with no word of why.
static void checkLatticeFits(const LatticeBox& box) {
    double sites = 1;
    for (int k = 0; k < box.dimension; ++k) sites *= box.cells[k] + 2.0 * box.wallLayers;
    // The solver holds about 1 kB per particle (fields, neighbour grid, the PPE's rows); the generator a tenth.
    const double solverBytes = 1000 * sites;
    const double memory = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGESIZE));
    char buf[320];
    if (sites > 2.0e9 || (memory > 0 && solverBytes > memory)) {
        std::snprintf(buf, sizeof buf, "spacing %g gives %.3g lattice sites with the walls; a run of them needs about %.3g GB "
                      "and this machine has %.3g GB%s: use a coarser spacing", box.spacing, sites, solverBytes / 1e9,
                      memory / 1e9, sites > 2.0e9 ? " (and mmps indexes particles with 32-bit integers, at most 2e9)" : "");
        throw InputError("system/generateDict", "spacing", 0, buf);
    }
}

template <int D>
ParticleSet<D> generateCheckedParticles(const GenerateSettings& g, const SchemeSettings& s, const PhysicalProperties& phys) {
    const LatticeBox box = latticeBox(g, s);
    for (int k = 0; k < D; ++k) {
        const double asked = g.domainMax[k] - g.domainMin[k];
        const double used = box.upper[k] - box.lower[k];
        // a spacing typed to 7 digits (a / 15 as 0.009733333) is a whole number of spacings: the lattice's extent is
        // then within 1e-6 of the domain's, far below what the particles resolve
        if (std::abs(asked - used) > 1e-6 * asked)
            std::printf("--> warning: domain extent along %c is %.10g, not a whole number of spacings; using %.10g (%d particles)\n",
                        "xyz"[k], asked, used, box.cells[k]);
    }
    checkLatticeFits(box);
    ParticleSet<D> ps = generateParticles<D>(g, box);
    ps.generated = generationStamp(g, box, phys);
    if (ps.count(fluidKind) == 0)
        throw InputError("system/generateDict", "regions", 0, "no fluid particles: the regions hold no lattice site (spacing too coarse, or all regions empty)");
    // A region that is not empty but holds no particle was not resolved by the spacing; one whose lattice sites
    // carry a volume more than 10 % off its own is resolved poorly (a bubble of a few spacings), and said so.
    int poor = 0;
    for (const Region& r : g.regions) {
        if (r.empty) continue;
        GenerateSettings single = g;
        single.regions = {r};
        const ParticleSet<D> only = generateParticles<D>(single, box);
        if (only.count(fluidKind) == 0)
            throw InputError("system/generateDict", r.where, r.line, "the region holds no lattice site: spacing " +
                                 std::to_string(g.spacing) + " is too coarse to resolve it");
        const double exact = regionVolume(r, D), sites = double(only.count(fluidKind)) * std::pow(g.spacing, D);
        if (exact > 0 && std::abs(sites / exact - 1) > 0.1 && ++poor <= 5)
            std::printf("--> warning: system/generateDict %s (line %d): its %zu lattice sites carry %s of %.4g against "
                        "its %.4g (%+.0f %%): spacing %g resolves it poorly\n", r.where.c_str(), r.line,
                        only.count(fluidKind), D == 2 ? "an area" : "a volume", sites, exact, 100 * (sites / exact - 1), g.spacing);
    }
    if (poor > 5) std::printf("--> warning: %d more regions resolved as poorly\n", poor - 5);
    std::fflush(stdout);
    return ps;
}

template ParticleSet<2> generateParticles<2>(const GenerateSettings&, const LatticeBox&);
template ParticleSet<3> generateParticles<3>(const GenerateSettings&, const LatticeBox&);
template ParticleSet<2> generateCheckedParticles<2>(const GenerateSettings&, const SchemeSettings&, const PhysicalProperties&);
template ParticleSet<3> generateCheckedParticles<3>(const GenerateSettings&, const SchemeSettings&, const PhysicalProperties&);

} // namespace mmps
