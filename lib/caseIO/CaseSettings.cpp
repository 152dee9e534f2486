#include "caseIO/CaseSettings.hpp"

#include "caseIO/Dictionary.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"

#include <cmath>
#include <random>
#include <sstream>

namespace mmps {

const char* toString(BoundaryType b) { return b == BoundaryType::noSlip ? "noSlip" : "freeSlip"; }

int PhysicalProperties::phaseIndex(const std::string& name) const {
    for (std::size_t i = 0; i < phases.size(); ++i)
        if (phases[i].name == name) return int(i);
    return -1;
}

namespace {

// The message for a phase name that constant/physicalProperties does not list: the list, and the near name.
std::string unknownPhase(const PhysicalProperties& p, const std::string& name) {
    std::vector<std::string> names;
    std::string list;
    for (const Phase& ph : p.phases) names.push_back(ph.name), list += (list.empty() ? "" : ", ") + ph.name;
    return "unknown phase '" + name + "'" + didYouMean(name, names) + " (the phases of constant/physicalProperties: " +
           list + ")";
}

std::string str(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

double positive(const DictEntry& d, const std::string& key) {
    const double v = d.at(key).asDouble();
    if (!(v > 0) || !std::isfinite(v)) d.at(key).fail("expected a number > 0, got " + str(v));
    return v;
}
double nonNegative(const DictEntry& d, const std::string& key) {
    const double v = d.at(key).asDouble();
    if (!(v >= 0) || !std::isfinite(v)) d.at(key).fail("expected a number >= 0, got " + str(v));
    return v;
}
double positiveOr(const DictEntry& d, const std::string& key, double def) {
    if (!d.has(key)) return d.get(key, def);
    return positive(d, key);
}
double fractionOr(const DictEntry& d, const std::string& key, double def) {
    const double v = d.get(key, def);
    if (!(v > 0 && v <= 1)) d.at(key).fail("expected a number in (0, 1], got " + str(v));
    return v;
}
std::vector<double> vectorOfDim(const DictEntry& d, int dimension, const std::string& what) {
    std::vector<double> v = d.asVector();
    if (int(v.size()) != dimension)
        d.fail("expected " + std::to_string(dimension) + " components (" + what + "), got " +
               std::to_string(v.size()));
    for (double x : v)
        if (!std::isfinite(x)) d.fail("expected finite numbers");
    return v;
}

} // namespace

PhysicalProperties readPhysicalProperties(const std::string& caseDir, int dimension) {
    const DictEntry d = readDictionary(caseDir, "constant/physicalProperties");
    d.allowKeys({"gravity", "phases", "surfaceTension"});
    PhysicalProperties p;
    p.gravity = vectorOfDim(d.at("gravity"), dimension,
                            "the case is " + std::to_string(dimension) + "D, from the domain in system/generateDict");
    const DictEntry phases = d.at("phases");
    phases.requireMap();
    for (const auto& [name, e] : phases.entries()) {
        e.requireMap();
        e.allowKeys({"rho", "mu", "compressible"});
        Phase ph;
        ph.name = name;
        ph.rho = positive(e, "rho");
        ph.mu = nonNegative(e, "mu");
        ph.compressible = e.get("compressible", false);
        p.phases.push_back(ph);
    }
    if (p.phases.empty()) phases.fail("expected at least one phase, e.g. water: {rho: 1000, mu: 1e-3}");
    if (d.has("surfaceTension")) {
        const DictEntry st = d.at("surfaceTension");
        if (!st.isSequence()) st.fail("expected a list of {between: [phaseA, phaseB], sigma: value}");
        for (std::size_t i = 0; i < st.size(); ++i) {
            const DictEntry e = st[i];
            e.requireMap();
            e.allowKeys({"between", "sigma"});
            const DictEntry between = e.at("between");
            if (!between.isSequence() || between.size() != 2) between.fail("expected two phase names [a, b]");
            SurfaceTensionPair pair;
            pair.phaseA = p.phaseIndex(between[0].asString());
            pair.phaseB = p.phaseIndex(between[1].asString());
            for (int k = 0; k < 2; ++k)
                if ((k == 0 ? pair.phaseA : pair.phaseB) < 0)
                    between[k].fail(unknownPhase(p, between[k].asString()));
            if (pair.phaseA == pair.phaseB) between.fail("expected two different phases");
            for (const SurfaceTensionPair& q : p.surfaceTension)
                if ((q.phaseA == pair.phaseA && q.phaseB == pair.phaseB) || (q.phaseA == pair.phaseB && q.phaseB == pair.phaseA))
                    between.fail("the pair [" + between[0].asString() + ", " + between[1].asString() +
                                 "] has a sigma already (an earlier entry of the list); give each pair once");
            pair.sigma = nonNegative(e, "sigma");
            p.surfaceTension.push_back(pair);
        }
    }
    return p;
}

SchemeSettings readSchemes(const std::string& caseDir) {
    const DictEntry d = readDictionary(caseDir, "system/mpsSchemes");
    d.allowKeys({"reGradient", "reLaplacian", "gamma", "densityRelaxationTime", "freeSurface", "pressureGradient",
                 "collision", "densitySmoothing", "surfaceTension", "compressibility", "viscosity", "particleShifting", "sourceKernel",
                 "wallDensity"});
    SchemeSettings s;
    s.reGradient = positiveOr(d, "reGradient", s.reGradient);
    s.reLaplacian = positiveOr(d, "reLaplacian", s.reLaplacian);
    for (const char* k : {"reGradient", "reLaplacian"}) {
        const double v = std::string(k) == "reGradient" ? s.reGradient : s.reLaplacian;
        if (v < 1.5 || v > 6.0) d.at(k).fail("expected a radius between 1.5 and 6 particle spacings");
    }
    if (d.has("densityRelaxationTime")) {
        if (d.has("gamma"))
            d.at("densityRelaxationTime").fail("either gamma or densityRelaxationTime, not both: densityRelaxationTime sets "
                                               "gamma = dt / densityRelaxationTime in every step; remove one of them");
        s.densityRelaxationTime = d.at("densityRelaxationTime").asDouble();
        if (!(s.densityRelaxationTime > 0)) d.at("densityRelaxationTime").fail("expected a time in seconds > 0");
    } else {
        s.gamma = d.get("gamma", s.gamma);
        if (!(s.gamma >= 0 && s.gamma <= 1)) d.at("gamma").fail("expected a number in [0, 1]");
    }

    s.sourceKernel = d.getChoice("sourceKernel", s.sourceKernel, {"eq9", "wendland"});
    s.wallDensity = d.getChoice("wallDensity", s.wallDensity, {"local", "densest"});

    const DictEntry fsRoot = d.optionalMap("freeSurface");
    fsRoot.allowKeys({"densityRatio", "neighbourRatio", "splashRatio", "densityPart"});
    s.surfaceDensityPart = fsRoot.getChoice("densityPart", s.surfaceDensityPart, {"everywhere", "awayFromSurface"});
    s.surfaceDensityRatio = fractionOr(fsRoot, "densityRatio", s.surfaceDensityRatio);
    s.surfaceNeighbourRatio = fractionOr(fsRoot, "neighbourRatio", s.surfaceNeighbourRatio);
    s.surfaceSplashRatio = fractionOr(fsRoot, "splashRatio", s.surfaceSplashRatio);
    if (s.surfaceSplashRatio > s.surfaceDensityRatio)
        fsRoot.fail("splashRatio must not exceed densityRatio");

    const DictEntry pg = d.optionalMap("pressureGradient");
    pg.allowKeys({"stabilisingTerm", "correctiveMatrix"});
    s.stabilisingTerm = pg.get("stabilisingTerm", s.stabilisingTerm);
    s.correctiveMatrix = pg.get("correctiveMatrix", s.correctiveMatrix);

    const DictEntry col = d.optionalMap("collision");
    col.allowKeys({"enabled", "alpha", "epsilon"});
    s.collision = col.get("enabled", s.collision);
    s.collisionAlpha = fractionOr(col, "alpha", s.collisionAlpha);
    s.collisionEpsilon = col.get("epsilon", s.collisionEpsilon);
    if (!(s.collisionEpsilon >= 0 && s.collisionEpsilon <= 1)) col.at("epsilon").fail("expected a number in [0, 1]");

    const DictEntry sh = d.optionalMap("particleShifting");
    sh.allowKeys({"enabled", "coefficient", "maxShift"});
    s.particleShifting = sh.get("enabled", s.particleShifting);
    s.shiftingCoefficient = sh.get("coefficient", s.shiftingCoefficient);
    if (!(s.shiftingCoefficient >= 0 && s.shiftingCoefficient <= 100)) sh.at("coefficient").fail("expected a number in [0, 100]");
    s.shiftingMaxShift = sh.get("maxShift", s.shiftingMaxShift);
    if (!(s.shiftingMaxShift > 0 && s.shiftingMaxShift <= 0.5)) sh.at("maxShift").fail("expected a number in (0, 0.5] (particle spacings per step)");

    const DictEntry ds = d.optionalMap("densitySmoothing");
    ds.allowKeys({"enabled", "selfWeight"});
    s.densitySmoothing = ds.get("enabled", s.densitySmoothing);
    s.densitySelfWeight = ds.get("selfWeight", s.densitySelfWeight);
    if (!(s.densitySelfWeight >= 0 && s.densitySelfWeight <= 1e3)) ds.at("selfWeight").fail("expected a number in [0, 1000]");

    const DictEntry visc = d.optionalMap("viscosity");
    visc.allowKeys({"scheme", "pressurePredictor", "stress", "interfaceMean"});
    s.viscosityScheme = visc.getChoice("scheme", s.viscosityScheme, {"explicit", "implicit"});
    s.viscosityPressurePredictor = visc.get("pressurePredictor", s.viscosityPressurePredictor);
    s.viscosityStress = visc.getChoice("stress", s.viscosityStress, {"laplacian", "full"});
    s.viscosityInterfaceMean = visc.getChoice("interfaceMean", s.viscosityInterfaceMean, {"harmonic", "arithmetic"});

    const DictEntry st = d.optionalMap("surfaceTension");
    st.allowKeys({"model", "smoothingRadius", "fitRadius", "repulsion"});
    s.surfaceTensionModel = st.getChoice("model", s.surfaceTensionModel, {"csf", "pressureJump"});
    s.surfaceSmoothingRadius = positiveOr(st, "smoothingRadius", s.surfaceSmoothingRadius);
    s.surfaceFitRadius = positiveOr(st, "fitRadius", s.surfaceFitRadius);
    for (const char* k : {"smoothingRadius", "fitRadius"}) {
        const double v = std::string(k) == "fitRadius" ? s.surfaceFitRadius : s.surfaceSmoothingRadius;
        if (v < 1.5 || v > 6.0) st.at(k).fail("expected a radius between 1.5 and 6 particle spacings");
    }
    s.surfaceRepulsion = st.has("repulsion") ? nonNegative(st, "repulsion") : st.get("repulsion", s.surfaceRepulsion);
    if (s.surfaceRepulsion > 1) st.at("repulsion").fail("expected a coefficient between 0 and 1 (0: off)");

    const DictEntry comp = d.optionalMap("compressibility");
    comp.allowKeys({"soundSpeed", "densityVariation", "term", "restState", "acousticDamping"});
    s.compressibleTerm = comp.getChoice("term", s.compressibleTerm, {"mixed", "paper"});
    s.compressibleRestState = comp.getChoice("restState", s.compressibleRestState, {"lattice", "equilibrium"});
    s.acousticDamping = comp.has("acousticDamping") ? nonNegative(comp, "acousticDamping") : comp.get("acousticDamping", 0.0);
    if (s.acousticDamping > 100)
        comp.at("acousticDamping").fail("expected a damping ratio between 0 and 100");
    s.densityVariation = positiveOr(comp, "densityVariation", s.densityVariation);
    if (s.densityVariation > 0.5) comp.at("densityVariation").fail("expected a fraction in (0, 0.5]");
    if (comp.has("soundSpeed")) {
        const DictEntry cs = comp.at("soundSpeed");
        if (!cs.isMap()) cs.fail("expected a map of phase name to sound speed, e.g. {air: 340}");
        for (const auto& [name, e] : cs.entries()) {
            const double c = e.asDouble();
            if (!(c > 0)) e.fail("expected a sound speed > 0 (m/s)");
            s.soundSpeed.emplace_back(name, c);
        }
    }
    return s;
}

namespace {
// regions: {type: bubbleLattice, min, max, counts, radius, radiusJitter, positionJitter, seed, minGap, phase}:
// counts[0] x counts[1] (x counts[2]) circles (spheres in 3D) on the lattice of cells that splits [min, max],
// each shifted from its cell centre by up to positionJitter times the cell size per axis and of radius
// radius (1 + radiusJitter u), u uniform in [-1, 1], drawn from a Mersenne twister seeded by `seed` (the same
// bubbles on every machine). A draw that comes closer than minGap l0 to another bubble
// or to the sides of [min, max] is drawn again (paper section 3.5: 36 bubbles, shifts and radii within +-50 %).
std::vector<Region> bubbleLattice(const DictEntry& e, const GenerateSettings& g, const PhysicalProperties* physics) {
    e.allowKeys({"type", "min", "max", "counts", "radius", "radiusJitter", "positionJitter", "seed", "minGap", "phase", "velocity"});
    const int D = g.dimension;
    const std::string dimName = "the case is " + std::to_string(D) + "D";
    const std::vector<double> lo = vectorOfDim(e.at("min"), D, dimName), hi = vectorOfDim(e.at("max"), D, dimName);
    const std::vector<double> countsValue = vectorOfDim(e.at("counts"), D, dimName);
    std::vector<int> counts(D);
    for (int k = 0; k < D; ++k) {
        if (!(hi[k] > lo[k])) e.at("max").fail("expected max > min in every component");
        counts[k] = int(countsValue[k]);
        if (counts[k] < 1 || counts[k] != countsValue[k]) e.at("counts").fail("expected positive whole numbers of bubbles per axis");
    }
    const double radius = positive(e, "radius");
    const double radiusJitter = e.get("radiusJitter", 0.0), positionJitter = e.get("positionJitter", 0.0);
    if (!(radiusJitter >= 0 && radiusJitter < 1)) e.at("radiusJitter").fail("expected a fraction in [0, 1)");
    if (!(positionJitter >= 0 && positionJitter <= 1)) e.at("positionJitter").fail("expected a fraction in [0, 1]");
    const int seed = e.get("seed", 1);
    const double gap = e.get("minGap", 2.0) * g.spacing;
    std::mt19937 gen{static_cast<std::uint32_t>(seed)};
    auto uniform = [&] { return (double(gen()) + 0.5) / 4294967296.0 * 2.0 - 1.0; };  // [-1, 1], exact everywhere
    std::vector<Region> out;
    int index[3] = {0, 0, 0};
    const int total = counts[0] * counts[1] * (D == 3 ? counts[2] : 1);
    for (int b = 0; b < total; ++b) {
        index[0] = b % counts[0], index[1] = (b / counts[0]) % counts[1], index[2] = D == 3 ? b / (counts[0] * counts[1]) : 0;
        Region r;
        r.type = D == 2 ? "circle" : "sphere";
        r.where = e.path() + " bubble " + std::to_string(b);
        r.line = e.line();
        bool placed = false;
        for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
            r.centre.assign(D, 0.0);
            for (int k = 0; k < D; ++k) {
                const double cell = (hi[k] - lo[k]) / counts[k];
                r.centre[k] = lo[k] + (index[k] + 0.5) * cell + positionJitter * cell * uniform();
            }
            r.radius = radius * (1 + radiusJitter * uniform());
            placed = true;
            for (int k = 0; k < D && placed; ++k)
                placed = r.centre[k] - r.radius >= lo[k] + gap && r.centre[k] + r.radius <= hi[k] - gap;
            for (const Region& o : out) {
                if (!placed) break;
                double d2 = 0;
                for (int k = 0; k < D; ++k) d2 += (r.centre[k] - o.centre[k]) * (r.centre[k] - o.centre[k]);
                placed = std::sqrt(d2) >= r.radius + o.radius + gap;
            }
        }
        if (!placed)
            e.fail("cannot place bubble " + std::to_string(b) + " at least minGap l0 from the others and the walls in 1000 draws; "
                   "lower radius, radiusJitter or positionJitter, or give the lattice more room");
        out.push_back(r);
    }
    const DictEntry ph = e.at("phase");
    const std::string name = ph.asString();
    const int phase = physics ? physics->phaseIndex(name) : -1;
    if (physics && phase < 0) ph.fail(unknownPhase(*physics, name));
    for (Region& r : out) {
        r.phase = phase;
        r.velocity = e.has("velocity") ? vectorOfDim(e.at("velocity"), D, dimName) : std::vector<double>(D, 0.0);
    }
    return out;
}
} // namespace

GenerateSettings readGenerateDict(const std::string& caseDir, const PhysicalProperties* physics) {
    const DictEntry d = readDictionary(caseDir, "system/generateDict");
    d.allowKeys({"spacing", "domain", "boundary", "regions", "jitter", "jitterSeed"});
    GenerateSettings g;
    g.spacing = positive(d, "spacing");
    g.jitter = d.has("jitter") ? nonNegative(d, "jitter") : d.get("jitter", 0.0);
    if (g.jitter > 0.1) d.at("jitter").fail("expected a fraction of the spacing between 0 and 0.1");
    g.jitterSeed = d.get("jitterSeed", 1);
    const DictEntry dom = d.at("domain");
    dom.requireMap();
    dom.allowKeys({"min", "max"});
    g.domainMin = dom.at("min").asVector();
    if (g.domainMin.size() != 2 && g.domainMin.size() != 3)
        dom.at("min").fail("expected 2 (2D) or 3 (3D) components");
    g.dimension = int(g.domainMin.size());
    g.domainMax = vectorOfDim(dom.at("max"), g.dimension, "as many as domain.min");
    const char* axes = "xyz";
    for (int k = 0; k < g.dimension; ++k) {
        const double L = g.domainMax[k] - g.domainMin[k];
        if (!(L > 0)) dom.at("max").fail(std::string("expected max > min along ") + axes[k]);
        if (L < 4 * g.spacing)
            d.at("spacing").fail(std::string("too coarse: the domain is less than 4 spacings along ") + axes[k]);
        if (L / g.spacing > 1e5) d.at("spacing").fail("too fine: more than 1e5 particles along one axis");
    }

    const std::vector<std::string> sideNames = {"xMin", "xMax", "yMin", "yMax", "zMin", "zMax"};
    const DictEntry b = d.optionalMap("boundary");
    b.allowKeys(std::vector<std::string>(sideNames.begin(), sideNames.begin() + 2 * g.dimension));
    for (int k = 0; k < g.dimension; ++k)
        for (int s = 0; s < 2; ++s) {
            const std::string t = b.getChoice(sideNames[2 * k + s], "noSlip", {"noSlip", "freeSlip"});
            g.boundary[k][s] = t == "noSlip" ? BoundaryType::noSlip : BoundaryType::freeSlip;
        }

    const DictEntry regs = d.at("regions");
    if (!regs.isSequence() || regs.size() == 0)
        regs.fail("expected a list of regions, e.g. - {type: box, min: [0, 0], max: [1, 1], phase: water}");
    const double tol = 1e-9 * (g.domainMax[0] - g.domainMin[0]) + 1e-12;
    for (std::size_t i = 0; i < regs.size(); ++i) {
        const DictEntry e = regs[i];
        e.requireMap();
        Region r;
        r.where = e.path();
        r.line = e.line();
        r.type = e.at("type").asChoice({"box", "circle", "sphere", "ellipse", "ellipsoid", "cylinder", "polygon", "bubbleLattice"});
        const std::string dimName = std::to_string(g.dimension) + "D";
        if (r.type == "bubbleLattice") {
            for (Region& b : bubbleLattice(e, g, physics)) g.regions.push_back(b);
            continue;
        }
        std::vector<double> lo(g.dimension), hi(g.dimension); // bounding box, for the inside-domain check
        if (r.type == "box") {
            e.allowKeys({"type", "min", "max", "phase", "velocity", "empty", "taylorGreen"});
            r.min = vectorOfDim(e.at("min"), g.dimension, "the case is " + dimName);
            r.max = vectorOfDim(e.at("max"), g.dimension, "the case is " + dimName);
            for (int k = 0; k < g.dimension; ++k)
                if (!(r.max[k] > r.min[k])) e.at("max").fail("expected max > min in every component");
            if (e.has("taylorGreen")) {
                const DictEntry tg = e.at("taylorGreen");
                tg.requireMap();
                tg.allowKeys({"amplitude", "cell"});
                r.taylorGreenAmplitude = tg.at("amplitude").asDouble();
                if (!std::isfinite(r.taylorGreenAmplitude))
                    tg.at("amplitude").fail("expected a finite speed (m/s)");
                r.taylorGreenCell = tg.has("cell") ? positive(tg, "cell") : r.max[0] - r.min[0];
            }
            lo = r.min, hi = r.max;
        } else if (r.type == "circle" || r.type == "sphere") {
            if (r.type == "circle" && g.dimension != 2) e.at("type").fail("a circle is 2D; use sphere in a 3D case");
            if (r.type == "sphere" && g.dimension != 3) e.at("type").fail("a sphere is 3D; use circle in a 2D case");
            e.allowKeys({"type", "centre", "radius", "phase", "velocity", "empty"});
            r.centre = vectorOfDim(e.at("centre"), g.dimension, "the case is " + dimName);
            r.radius = positive(e, "radius");
            for (int k = 0; k < g.dimension; ++k) lo[k] = r.centre[k] - r.radius, hi[k] = r.centre[k] + r.radius;
        } else if (r.type == "ellipse" || r.type == "ellipsoid") {
            if (r.type == "ellipse" && g.dimension != 2) e.at("type").fail("an ellipse is 2D; use ellipsoid in a 3D case");
            if (r.type == "ellipsoid" && g.dimension != 3) e.at("type").fail("an ellipsoid is 3D; use ellipse in a 2D case");
            e.allowKeys({"type", "centre", "semiAxes", "phase", "velocity", "empty"});
            r.centre = vectorOfDim(e.at("centre"), g.dimension, "the case is " + dimName);
            r.semiAxes = vectorOfDim(e.at("semiAxes"), g.dimension, "one semi-axis per axis of the " + dimName + " case");
            for (int k = 0; k < g.dimension; ++k) {
                if (!(r.semiAxes[k] > 0)) e.at("semiAxes").fail("expected positive semi-axes (m)");
                lo[k] = r.centre[k] - r.semiAxes[k], hi[k] = r.centre[k] + r.semiAxes[k];
            }
        } else if (r.type == "polygon") {
            if (g.dimension != 2) e.at("type").fail("a polygon is 2D; use box, sphere, ellipsoid or cylinder in a 3D case");
            e.allowKeys({"type", "vertices", "phase", "velocity", "empty"});
            const DictEntry vs = e.at("vertices");
            if (!vs.isSequence() || vs.size() < 3)
                vs.fail("expected a list of at least 3 points [x, y], the outline in order, e.g. [[0, 0], [1, 0], [0, 1]]");
            for (std::size_t v = 0; v < vs.size(); ++v) r.vertices.push_back(vectorOfDim(vs[v], 2, "the case is 2D"));
            double area2 = 0;  // twice the signed area: a degenerate outline fills nothing
            for (std::size_t v = 0; v < r.vertices.size(); ++v) {
                const auto& a = r.vertices[v];
                const auto& b = r.vertices[(v + 1) % r.vertices.size()];
                area2 += a[0] * b[1] - b[0] * a[1];
                for (int k = 0; k < 2; ++k) lo[k] = v ? std::min(lo[k], a[k]) : a[k], hi[k] = v ? std::max(hi[k], a[k]) : a[k];
            }
            // An outline that crosses itself (a bow tie) fills by the even-odd rule a shape that is not the one meant,
            // and its shoelace area cancels: name the two edges that cross.
            const std::size_t nv = r.vertices.size();
            const auto cross = [&](std::size_t o, std::size_t a, std::size_t b) {  // (v_a - v_o) x (v_b - v_o)
                const auto &vo = r.vertices[o % nv], &va = r.vertices[a % nv], &vb = r.vertices[b % nv];
                return (va[0] - vo[0]) * (vb[1] - vo[1]) - (va[1] - vo[1]) * (vb[0] - vo[0]);
            };
            const auto opposite = [](double x, double y) { return (x > 0 && y < 0) || (x < 0 && y > 0); };
            for (std::size_t a = 0; a < nv; ++a)
                for (std::size_t b = a + 2; b < nv; ++b) {
                    if (a == 0 && b == nv - 1) continue;  // neighbours through the closing edge
                    if (opposite(cross(a, a + 1, b), cross(a, a + 1, b + 1)) && opposite(cross(b, b + 1, a), cross(b, b + 1, a + 1)))
                        vs.fail("the outline crosses itself: the edge from vertex " + std::to_string(a) + " to " +
                                std::to_string((a + 1) % nv) + " crosses the edge from vertex " + std::to_string(b) +
                                " to " + std::to_string((b + 1) % nv) + " (vertices counted from 0); list them in order "
                                "round the outline");
                }
            if (!(std::abs(area2) > 0)) vs.fail("the vertices enclose no area (all on one line)");
        } else {
            if (g.dimension != 3) e.at("type").fail("a cylinder is 3D; use box or circle in a 2D case");
            e.allowKeys({"type", "base", "axis", "radius", "phase", "velocity", "empty"});
            r.base = vectorOfDim(e.at("base"), 3, "the case is 3D");
            r.axis = vectorOfDim(e.at("axis"), 3, "the case is 3D");
            r.radius = positive(e, "radius");
            double len2 = 0;
            for (double a : r.axis) len2 += a * a;
            if (!(len2 > 0)) e.at("axis").fail("expected a non-zero axis vector (its length is the height)");
            for (int k = 0; k < 3; ++k) {
                const double top = r.base[k] + r.axis[k];
                const double ext = r.radius * std::sqrt(std::max(0.0, 1 - r.axis[k] * r.axis[k] / len2));
                lo[k] = std::min(r.base[k], top) - ext;
                hi[k] = std::max(r.base[k], top) + ext;
            }
        }
        for (int k = 0; k < g.dimension; ++k)
            if (lo[k] < g.domainMin[k] - tol || hi[k] > g.domainMax[k] + tol)
                e.fail(std::string("region reaches outside the domain (or into its walls) along ") + axes[k] + ": it spans " +
                       formatNumber(lo[k]) + " to " + formatNumber(hi[k]) + ", the domain " + formatNumber(g.domainMin[k]) +
                       " to " + formatNumber(g.domainMax[k]) + "; keep it inside domain.min/max");
        r.empty = e.get("empty", false);
        if (r.empty) {
            if (e.has("phase")) e.at("phase").fail("an empty region takes no phase");
        } else {
            const DictEntry ph = e.at("phase");
            const std::string name = ph.asString();
            if (physics) {
                r.phase = physics->phaseIndex(name);
                if (r.phase < 0) ph.fail(unknownPhase(*physics, name));
            }
        }
        r.velocity = e.has("velocity") ? vectorOfDim(e.at("velocity"), g.dimension, "the case is " + dimName)
                                       : std::vector<double>(g.dimension, 0.0);
        g.regions.push_back(r);
    }
    return g;
}

int readDimension(const std::string& caseDir) {
    const DictEntry d = readDictionary(caseDir, "system/generateDict");
    const DictEntry min = d.at("domain").at("min");
    const std::size_t n = min.asVector().size();
    if (n != 2 && n != 3) min.fail("expected 2 (2D) or 3 (3D) components");
    return int(n);
}

ControlSettings readControlDict(const std::string& caseDir) {
    const DictEntry d = readDictionary(caseDir, "system/controlDict");
    d.allowKeys({"endTime", "deltaT", "writeInterval", "maxCourant", "maxDiffusion", "maxCapillary", "backend", "threads",
                 "logInterval", "functions", "startFrom", "startTime", "stopAt", "maxSpeedRatio", "writeFields"});
    ControlSettings c;
    c.endTime = nonNegative(d, "endTime");
    c.deltaT = positive(d, "deltaT");
    c.writeInterval = positive(d, "writeInterval");
    if (c.endTime > 0 && c.writeInterval > c.endTime) {
        std::ostringstream msg;
        msg << "system/controlDict: writeInterval " << c.writeInterval << " is longer than endTime " << c.endTime
            << ": only the start and the end state are written";
        log::warning(msg.str());
    }
    c.maxCourant = positiveOr(d, "maxCourant", c.maxCourant);
    if (c.maxCourant > 1) d.at("maxCourant").fail("expected a number in (0, 1]");
    c.maxDiffusion = positiveOr(d, "maxDiffusion", c.maxDiffusion);
    if (c.maxDiffusion > 0.5) d.at("maxDiffusion").fail("expected a number in (0, 0.5]");
    c.maxCapillary = positiveOr(d, "maxCapillary", c.maxCapillary);
    if (c.maxCapillary > 1) d.at("maxCapillary").fail("expected a number in (0, 1]");
    c.backend = d.getChoice("backend", c.backend, {"cpu", "cuda", "auto"});
    c.threads = d.get("threads", c.threads);
    if (c.threads < 0) d.at("threads").fail("expected 0 (all cores) or a positive number of threads");
    c.logInterval = positiveOr(d, "logInterval", c.logInterval);
    if (c.deltaT > c.endTime && c.endTime > 0)
        d.at("deltaT").fail("deltaT is larger than endTime; expected deltaT <= endTime");
    c.startFrom = d.getChoice("startFrom", c.startFrom, {"firstTime", "latestTime", "startTime"});
    if (c.startFrom == "startTime") {
        if (!d.has("startTime")) d.fail("startFrom: startTime needs the key 'startTime' (the time directory to start from)");
        c.startTime = nonNegative(d, "startTime");
    } else if (d.has("startTime")) {
        d.at("startTime").fail("startTime is only read with startFrom: startTime; remove it or set startFrom: startTime");
    }
    c.stopAt = d.getChoice("stopAt", c.stopAt, {"endTime", "writeNow"});
    if (d.has("writeFields")) {
        const DictEntry w = d.at("writeFields");
        if (!w.isSequence()) w.fail("expected a list of field names, e.g. [vorticity, density]");
        for (std::size_t k = 0; k < w.size(); ++k) c.writeFields.push_back(w[k].asChoice({"vorticity", "density"}));
    }
    c.maxSpeedRatio = d.get("maxSpeedRatio", c.maxSpeedRatio);
    if (!(c.maxSpeedRatio == 0 || c.maxSpeedRatio >= 1)) d.at("maxSpeedRatio").fail("expected 0 (no speed guard) or a number >= 1");
    if (d.has("functions")) {
        const DictEntry fns = d.at("functions");
        if (!fns.isMap()) fns.fail("expected a map of function names to {type: bubbles, interval: ...}");
        for (const auto& [name, e] : fns.entries()) {
            if (!e.isMap()) e.fail("expected a dictionary {type: bubbles, interval: ...}");
            FunctionObject f;
            f.name = name;
            if (!e.has("type")) e.fail("key 'type' is required: bubbles, pressureJump, energy or probes");
            f.type = e.at("type").asChoice({"bubbles", "pressureJump", "energy", "probes"});
            if (f.type == "energy") e.allowKeys({"type", "interval"});
            else if (f.type == "pressureJump") e.allowKeys({"type", "interval", "phase", "linkDistance", "band"});
            else if (f.type == "probes") e.allowKeys({"type", "interval", "points", "radius"});
            else e.allowKeys({"type", "interval", "phase", "linkDistance", "smoothingRadius"});
            if (f.type == "probes") {
                // the points' dimension and place are checked against generateDict in readCase
                const DictEntry pts = e.at("points");
                if (!pts.isSequence() || pts.size() == 0) pts.fail("expected a list of points [[x, y], ...]");
                for (std::size_t k = 0; k < pts.size(); ++k) {
                    const DictEntry pt = pts[k];
                    if (!pt.isSequence()) pt.fail("expected a point [x, y] or [x, y, z]");
                    std::vector<double> x;
                    for (std::size_t m = 0; m < pt.size(); ++m) x.push_back(pt[m].asDouble());
                    f.points.push_back(x);
                }
                f.radius = positiveOr(e, "radius", 0.0);
            }
            f.interval = positive(e, "interval");
            if (e.has("phase")) f.phase = e.at("phase").asString();
            if (f.type != "energy") f.linkDistance = positiveOr(e, "linkDistance", f.linkDistance);  // energy takes no bubbles
            if (f.type == "bubbles") f.smoothingRadius = positiveOr(e, "smoothingRadius", f.smoothingRadius);
            if (f.type == "pressureJump") f.band = positiveOr(e, "band", f.band);
            c.functions.push_back(f);
        }
    }
    return c;
}

SolutionSettings readSolution(const std::string& caseDir, const std::string& block) {
    const DictEntry d = readDictionary(caseDir, "system/mpsSolution");
    d.allowKeys({"pressure", "viscosity"});
    SolutionSettings s;
    // The implicit viscous matrix is rho/dt on the diagonal plus a Laplacian that is small beside it where the
    // viscous limit would hold, so a diagonal preconditioner needs a few more CG iterations than incomplete
    // Cholesky but spares its factorisation of the D matrices every step: 18-37 % less wall time per run than
    // Eigen's factor, 9-18 % less than IC0 (bench/viscousPreconditioner.sh).
    if (block == "viscosity") s.preconditioner = "diagonal";
    const DictEntry p = d.optionalMap(block);
    p.allowKeys({"solver", "preconditioner", "ordering", "tolerance", "maxIter", "initialGuess"});
    s.solver = p.getChoice("solver", s.solver, {"CG", "CHOLMOD"});
    s.preconditioner = p.getChoice("preconditioner", s.preconditioner, {"IC0", "incompleteCholesky", "diagonal", "none"});
    if (s.solver == "CG" && s.preconditioner == "incompleteCholesky")
        s.ordering = p.getChoice("ordering", s.ordering, {"natural", "AMD"});
    else if (p.has("ordering"))
        p.at("ordering").fail("applies to the incompleteCholesky preconditioner of CG only; remove it");
    s.tolerance = positiveOr(p, "tolerance", s.tolerance);
    if (s.tolerance >= 1) p.at("tolerance").fail("expected a relative tolerance < 1, e.g. 1e-8");
    s.maxIter = p.get("maxIter", s.maxIter);
    if (s.maxIter < 1) p.at("maxIter").fail("expected a positive number of iterations");
    if (block == "pressure" && s.solver == "CG")
        s.initialGuess = p.getChoice("initialGuess", s.initialGuess, {"previous", "extrapolated"});
    else if (p.has("initialGuess"))
        p.at("initialGuess").fail("applies to the pressure block's CG only; remove it");
    return s;
}

CaseSettings readCase(const std::string& caseDir) {
    CaseSettings c;
    c.caseDir = caseDir;
    // generateDict first: its domain fixes the dimension that the gravity vector must match.
    c.physics = readPhysicalProperties(caseDir, readDimension(caseDir));
    c.generate = readGenerateDict(caseDir, &c.physics);
    {
        std::error_code ec;
        c.controlDictTime = std::filesystem::last_write_time(std::filesystem::path(caseDir) / "system" / "controlDict", ec);
    }
    c.control = readControlDict(caseDir);
    c.schemes = readSchemes(caseDir);
    c.solution = readSolution(caseDir);
    // The viscosity block is checked even where the explicit scheme leaves it unused, so that a misspelt key in it
    // is reported the first time, not when the scheme is switched.
    const SolutionSettings viscositySolution = readSolution(caseDir, "viscosity");
    if (c.schemes.viscosityScheme == "implicit") c.viscositySolution = viscositySolution;
    for (const auto& [name, cs] : c.schemes.soundSpeed) {
        const int k = c.physics.phaseIndex(name);
        if (k < 0)
            throw InputError("system/mpsSchemes", "compressibility.soundSpeed." + name, 0,
                             unknownPhase(c.physics, name));
        if (!c.physics.phases[k].compressible)
            throw InputError("system/mpsSchemes", "compressibility.soundSpeed." + name, 0,
                             "phase '" + name + "' is not compressible; set compressible: true for it in "
                             "constant/physicalProperties or remove this entry");
    }
    for (const FunctionObject& f : c.control.functions) {
        if (f.type != "probes") continue;
        const std::string key = "functions." + f.name + ".points";
        bool anyInside = false;
        for (std::size_t k = 0; k < f.points.size(); ++k) {
            if (int(f.points[k].size()) != c.generate.dimension)
                throw InputError("system/controlDict", key, 0, "point " + std::to_string(k) + " has " +
                                 std::to_string(f.points[k].size()) + " coordinates; the case is " +
                                 std::to_string(c.generate.dimension) + "D");
            bool in = true;
            for (int m = 0; m < c.generate.dimension; ++m)
                in = in && f.points[k][m] >= c.generate.domainMin[m] && f.points[k][m] <= c.generate.domainMax[m];
            anyInside = anyInside || in;
        }
        if (!anyInside)
            throw InputError("system/controlDict", key, 0, "every point lies outside the domain of system/generateDict");
    }
    for (const FunctionObject& f : c.control.functions)
        if (!f.phase.empty() && c.physics.phaseIndex(f.phase) < 0)
            throw InputError("system/controlDict", "functions." + f.name + ".phase", 0,
                             unknownPhase(c.physics, f.phase));
    if (c.physics.phases.size() > 8)
        throw InputError("constant/physicalProperties", "phases", 0, "at most 8 phases are supported");
    return c;
}

} // namespace mmps
