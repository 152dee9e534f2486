// Particle generation, the VTU round trip and the PPE matrix.
#include "CaseFixture.hpp"
#include "caseIO/CaseSettings.hpp"
#include "core/Error.hpp"
#include "output/ParticleIO.hpp"
#include "preprocessing/ParticleGenerator.hpp"
#include "pressure/SymmetricSolver.hpp"
#include "pressure/ZeroFillIncompleteCholesky.hpp"
#include "timeStepping/SemiImplicitSolver.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace mmps;
using mmps::test::CaseFixture;

TEST_CASE("generator: lattice, walls and regions in 2D", "[unit][generate]") {
    CaseFixture c;
    const CaseSettings s = readCase(c.dir());
    const LatticeBox box = latticeBox(s.generate, s.schemes);
    CHECK(box.cells[0] == 20);
    CHECK(box.cells[1] == 15);
    CHECK(box.wallLayers == 3);  // re = 2.1 l0: wall + 2 dummy layers
    const ParticleSet<2> ps = generateParticles<2>(s.generate, box);
    CHECK(ps.count(fluidKind) == 5 * 10);
    const std::size_t all = std::size_t((20 + 6) * (15 + 6));
    CHECK(ps.count(wallKind) + ps.count(dummyKind) == all - 20 * 15);
    CHECK(ps.count(wallKind) == std::size_t(22 * 17 - 20 * 15));
}

namespace {
// The particles that mmpsGenerate makes from these two dictionaries (the rest of the dam-break case).
template <int D>
ParticleSet<D> generatedFrom(const std::string& generateDict, const std::string& physicalProperties) {
    auto files = mmps::test::damBreakDictionaries();
    files["system/generateDict"] = generateDict;
    files["constant/physicalProperties"] = physicalProperties;
    CaseFixture c(files);
    const CaseSettings s = readCase(c.dir());
    return generateParticles<D>(s.generate, latticeBox(s.generate, s.schemes));
}
} // namespace

TEST_CASE("generator: later regions override earlier ones, empty regions remove particles (3D)", "[unit][generate]") {
    const ParticleSet<3> ps = generatedFrom<3>(
        "spacing: 0.1\ndomain: {min: [0, 0, 0], max: [1, 1, 1]}\nregions:\n"
        "  - {type: box, min: [0, 0, 0], max: [1, 1, 1], phase: water}\n"
        "  - {type: sphere, centre: [0.5, 0.5, 0.5], radius: 0.3, phase: air, velocity: [0, 1, 0]}\n"
        "  - {type: cylinder, base: [0.5, 0.8, 0.5], axis: [0, 0.2, 0], radius: 0.15, empty: true}\n",
        "gravity: [0, -9.81, 0]\nphases:\n  water: {rho: 1000, mu: 1}\n  air: {rho: 1, mu: 0.1}\n");
    std::size_t air = 0, water = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != fluidKind) continue;
        if (ps.phase[i] == 1) {
            ++air;
            CHECK(ps.velocity[i][1] == 1.0);
            CHECK(norm(ps.position[i] - Vec<3>{{0.5, 0.5, 0.5}}) <= 0.3);
        } else {
            ++water;
        }
    }
    CHECK(air > 0);
    // exactly the lattice sites (0.05 + 0.1 k) inside the sphere
    std::size_t sites = 0;
    for (int a = 0; a < 10; ++a)
        for (int b = 0; b < 10; ++b)
            for (int k = 0; k < 10; ++k)
                sites += norm(Vec<3>{{0.05 + 0.1 * a - 0.5, 0.05 + 0.1 * b - 0.5, 0.05 + 0.1 * k - 0.5}}) <= 0.3;
    CHECK(air == sites);
    CHECK(air + water < 1000);  // the cylinder emptied some sites
}

TEST_CASE("generator: ellipse, ellipsoid and polygon regions hold exactly their lattice sites", "[unit][generate]") {
    const ParticleSet<2> ps = generatedFrom<2>(
        "spacing: 0.05\ndomain: {min: [0, 0], max: [1, 1]}\nregions:\n"
        "  - {type: box, min: [0, 0], max: [1, 1], phase: water}\n"
        "  - {type: ellipse, centre: [0.5, 0.3], semiAxes: [0.3, 0.15], phase: air}\n"
        // a triangle with a notch (a non-convex outline, clockwise): the even-odd rule
        "  - {type: polygon, vertices: [[0.1, 0.6], [0.5, 0.95], [0.9, 0.6], [0.5, 0.75]], phase: air}\n",
        "gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1}\n  air: {rho: 1, mu: 0.1}\n");
    // The same test written independently: inside the ellipse, or inside the notched triangle (above both lower
    // edges through (0.5, 0.75), below both upper edges through (0.5, 0.95)).
    auto expectAir = [](double x, double y) {
        const double q = (x - 0.5) * (x - 0.5) / 0.09 + (y - 0.3) * (y - 0.3) / 0.0225;
        const double dx = std::abs(x - 0.5);
        const bool triangle = y < 0.95 - dx * 0.35 / 0.4 && y > 0.75 - dx * 0.15 / 0.4 && dx < 0.4;
        return q <= 1 || triangle;
    };
    std::size_t air = 0, expected = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != fluidKind) continue;
        const bool want = expectAir(ps.position[i][0], ps.position[i][1]);
        CHECK((ps.phase[i] == 1) == want);
        air += ps.phase[i] == 1, expected += want;
    }
    CHECK(air == expected);
    CHECK(air > 60);

    const ParticleSet<3> ps3 = generatedFrom<3>(
        "spacing: 0.1\ndomain: {min: [0, 0, 0], max: [1, 1, 1]}\nregions:\n"
        "  - {type: box, min: [0, 0, 0], max: [1, 1, 1], phase: water}\n"
        "  - {type: ellipsoid, centre: [0.5, 0.5, 0.5], semiAxes: [0.4, 0.2, 0.3], phase: air}\n",
        "gravity: [0, -9.81, 0]\nphases:\n  water: {rho: 1000, mu: 1}\n  air: {rho: 1, mu: 0.1}\n");
    std::size_t air3 = 0, sites = 0;
    for (std::size_t i = 0; i < ps3.size(); ++i) air3 += ps3.kind[i] == fluidKind && ps3.phase[i] == 1;
    for (int a = 0; a < 10; ++a)
        for (int b = 0; b < 10; ++b)
            for (int k = 0; k < 10; ++k) {
                const double x = 0.05 + 0.1 * a - 0.5, y = 0.05 + 0.1 * b - 0.5, z = 0.05 + 0.1 * k - 0.5;
                sites += x * x / 0.16 + y * y / 0.04 + z * z / 0.09 <= 1;
            }
    CHECK(air3 == sites);
    CHECK(air3 > 20);
}

TEST_CASE("generator: Taylor-Green vortices on top of the region's velocity, anchored at the box's corner", "[unit][generate]") {
    auto files = mmps::test::damBreakDictionaries();
    files["system/generateDict"] =
        "spacing: 0.05\ndomain: {min: [0, 0], max: [1, 1]}\nregions:\n"
        "  - {type: box, min: [0, 0], max: [1, 1], phase: water}\n"
        "  - {type: box, min: [0.2, 0.4], max: [0.8, 1], phase: water, velocity: [0.5, 0], taylorGreen: {amplitude: 2, cell: 0.3}}\n";
    CaseFixture c(files);
    const CaseSettings s = readCase(c.dir());
    const ParticleSet<2> ps = generateParticles<2>(s.generate, latticeBox(s.generate, s.schemes));
    const double k = M_PI / 0.3;
    std::size_t inVortices = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != fluidKind) continue;
        const Vec<2> x = ps.position[i];
        if (x[0] < 0.2 || x[0] > 0.8 || x[1] < 0.4) {  // the first region: at rest
            CHECK(norm(ps.velocity[i]) == 0.0);
            continue;
        }
        ++inVortices;
        const double X = k * (x[0] - 0.2), Y = k * (x[1] - 0.4);
        CHECK(ps.velocity[i][0] == Approx(0.5 + 2 * std::sin(X) * std::cos(Y)).margin(1e-12));
        CHECK(ps.velocity[i][1] == Approx(-2 * std::cos(X) * std::sin(Y)).margin(1e-12));
    }
    CHECK(inVortices == 12 * 12);
}

TEMPLATE_TEST_CASE_SIG("VTU write/read round trip keeps every field bit for bit", "[unit][io]", ((int D), D), 2, 3) {
    ParticleSet<D> ps;
    for (int i = 0; i < 50; ++i) {
        Vec<D> x, u;
        for (int k = 0; k < D; ++k) x[k] = 0.1 * i + 1e-13 * k, u[k] = std::sin(i + k);
        ps.add(x, u, i % 3 - 1, i % 3);
        ps.pressure.back() = 1000.0 / (i + 1);
    }
    ps.id[7] = 123456789012LL;
    CaseFixture c(std::map<std::string, std::string>{});
    std::filesystem::create_directories(c.dir() + "/0.5");
    const std::string file = c.dir() + "/0.5/particles.vtu";
    writeParticles<D>(file, ps, 0.5);
    writePvd(c.dir());
    double t = -1;
    const ParticleSet<D> back = readParticles<D>(file, &t);
    CHECK(t == 0.5);
    REQUIRE(back.size() == ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
        for (int k = 0; k < D; ++k) {
            CHECK(back.position[i][k] == ps.position[i][k]);
            CHECK(back.velocity[i][k] == ps.velocity[i][k]);
        }
        CHECK(back.pressure[i] == ps.pressure[i]);
        CHECK(back.id[i] == ps.id[i]);
        CHECK(back.phase[i] == ps.phase[i]);
        CHECK(back.kind[i] == ps.kind[i]);
    }
    const auto times = listTimes(c.dir());
    REQUIRE(times.size() == 1);
    CHECK(times[0].first == "0.5");
    std::ifstream pvd(c.dir() + "/particles.pvd");
    std::string text((std::istreambuf_iterator<char>(pvd)), {});
    CHECK(text.find("file=\"0.5/particles.vtu\"") != std::string::npos);
}

TEST_CASE("particles.vtu records what it was generated from, and the solver's start check reads it", "[unit][io][generate]") {
    CaseFixture c;
    CaseSettings s = readCase(c.dir());
    const LatticeBox box = latticeBox(s.generate, s.schemes);
    ParticleSet<2> ps = generateParticles<2>(s.generate, box);
    ps.generated = generationStamp(s.generate, box, s.physics);
    std::filesystem::create_directories(c.dir() + "/0");
    const std::string file = c.dir() + "/0/particles.vtu";
    writeParticles<2>(file, ps, 0.0);
    ParticleSet<2> back = readParticles<2>(file);
    CHECK(back.generated.spacing == s.generate.spacing);
    CHECK(back.generated.domainMin == s.generate.domainMin);
    CHECK(back.generated.domainMax == s.generate.domainMax);
    CHECK(back.generated.wallLayers == box.wallLayers);
    REQUIRE(back.generated.phases.size() == s.physics.phases.size());
    CHECK(back.generated.phases[0] == s.physics.phases[0].name);
    CHECK_NOTHROW(checkParticlesMatchCase<2>(back, s.generate, s.schemes, s.physics, "0/particles.vtu"));
    auto message = [&](const GenerateSettings& g, const SchemeSettings& sch, const PhysicalProperties& phys) {
        try {
            checkParticlesMatchCase<2>(back, g, sch, phys, "0/particles.vtu");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    GenerateSettings finer = s.generate;
    finer.spacing *= 0.8;
    CHECK(message(finer, s.schemes, s.physics).find("generated with spacing") != std::string::npos);
    GenerateSettings wider = s.generate;
    wider.domainMax[0] *= 2;
    CHECK(message(wider, s.schemes, s.physics).find("generated in the domain") != std::string::npos);
    SchemeSettings wide = s.schemes;
    wide.reGradient = 4.1;  // needs more dummy layers than were generated
    CHECK(message(s.generate, wide, s.physics).find("wall layers") != std::string::npos);
    PhysicalProperties renamed = s.physics;
    renamed.phases[0].name += "X";
    CHECK(message(s.generate, s.schemes, renamed).find("generated with the phases") != std::string::npos);
    // a fluid particle whose phase is not in the list (the utilities read such a file out of bounds before)
    {
        ParticleSet<2> outOfList = back;
        int fluid = 0;
        while (outOfList.kind[fluid] != fluidKind) ++fluid;
        outOfList.phase[fluid] = int(s.physics.phases.size());
        std::string what;
        try {
            checkParticlePhases<2>(outOfList, s.physics, "0/particles.vtu");
        } catch (const InputError& e) {
            what = e.what();
        }
        CHECK(what.find("has phase " + std::to_string(s.physics.phases.size())) != std::string::npos);
        CHECK(what.find("0/particles.vtu") != std::string::npos);
        CHECK_THROWS_AS(readCaseParticles<2>(c.dir(), "0", renamed), InputError);  // the utilities' read
        CHECK_NOTHROW(readCaseParticles<2>(c.dir(), "0", s.physics));
    }
    // a particle far outside the box and its walls, and a non-finite value, in a file
    back.position[0][0] = 1e3;
    CHECK(message(s.generate, s.schemes, s.physics).find("lies outside the domain") != std::string::npos);
    back.position[0][0] = std::nan("");
    writeParticles<2>(file, back, 0.0);
    CHECK_THROWS_AS(readParticles<2>(file), InputError);
    back.position[0][0] = ps.position[0][0];
    back.id[1] = back.id[2];
    writeParticles<2>(file, back, 0.0);
    CHECK_THROWS_AS(readParticles<2>(file), InputError);
}

TEST_CASE("a truncated VTU file is an input error, not a crash", "[unit][io]") {
    ParticleSet<2> ps;
    for (int i = 0; i < 100; ++i) ps.add(Vec<2>{{0.01 * i, 0}}, Vec<2>::zero(), 0, 0);
    CaseFixture c(std::map<std::string, std::string>{});
    std::filesystem::create_directories(c.dir());
    const std::string file = c.dir() + "/particles.vtu";
    writeParticles<2>(file, ps, 0);
    std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
    CHECK_THROWS_AS(readParticles<2>(file), InputError);
    CHECK_THROWS_AS(readParticles<2>(c.dir() + "/missing.vtu"), InputError);
}

TEST_CASE("timeName gives OpenFOAM-like directory names", "[unit][io]") {
    CHECK(timeName(0) == "0");
    CHECK(timeName(0.05) == "0.05");
    CHECK(timeName(0.1 + 0.2) == "0.3");
    CHECK(timeName(1.25) == "1.25");
    // more digits where 6 would give two write times one name (writeInterval 1e-5 at t = 100), as OpenFOAM's
    // timePrecision grows; never fewer again in the run
    CHECK(timePrecision(1.0, 0.05) == 6);
    CHECK(timeName(100.0) == timeName(100.0 - 1e-5));  // both "100" at 6 digits
    const int digits = timePrecision(100.0, 1e-5);
    CHECK(digits == 7);
    CHECK(timeName(100.0 - 1e-5, digits) == "99.99999");
    CHECK(timeName(100.0 - 2e-5, digits) == "99.99998");
    CHECK(timeName(100.0, digits) == "100");
    CHECK(timeName(0.05, digits) == "0.05");
}

TEST_CASE("CHOLMOD on a matrix that is not positive definite is a solver error, not an unconverged solve", "[unit][pressure]") {
    const int n = 4;
    Eigen::SparseMatrix<double> A(n, n);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) t.emplace_back(i, i, i == 2 ? -1.0 : 2.0);
    A.setFromTriplets(t.begin(), t.end());
    SolutionSettings settings;
    settings.solver = "CHOLMOD";
    SymmetricSolver solver(settings);
    Eigen::VectorXd b = Eigen::VectorXd::Ones(n), x = Eigen::VectorXd::Zero(n);
    CHECK_THROWS_AS(solver.solve(A, b, x), SolverError);
    t.clear();
    for (int i = 0; i < n; ++i) t.emplace_back(i, i, 2.0);
    A.setFromTriplets(t.begin(), t.end());
    const SolveResult r = solver.solve(A, b, x);
    CHECK(r.converged);
    CHECK(std::abs(x[2] - 0.5) < 1e-14);
}

TEST_CASE("PPE matrix Eqs. (10)/(13) is symmetric and positive definite", "[unit][pressure]") {
    CaseFixture c;
    const CaseSettings s = readCase(c.dir());
    ParticleSet<2> ps = generateParticles<2>(s.generate, latticeBox(s.generate, s.schemes));
    SemiImplicitSolver<2> solver(s, ps, 0.0);
    solver.advance(1e-3);
    // re-assemble on the solver's final state through a second step and inspect the matrix
    PressurePoisson<2> ppe(s.solution);
    // Build a small system by hand from the solver's particles.
    const ParticleSet<2>& p = solver.particles();
    CellGrid<2> grid(Vec<2>{{-0.1, -0.1}}, Vec<2>{{0.5, 0.4}}, solver.constants().reL);
    grid.build(p.position);
    std::vector<double> rho(p.size(), 1000.0), mu(p.size(), 1e-3);
    ParticleView<2> v;
    v.n = int(p.size()), v.position = p.position.data(), v.velocity = p.velocity.data(), v.pressure = p.pressure.data();
    v.kind = p.kind.data(), v.phase = p.phase.data(), v.rho = rho.data(), v.mu = mu.data(), v.grid = grid.view();
    std::vector<char> in(p.size(), 0);
    std::vector<double> b(p.size(), 1.0);
    for (std::size_t i = 0; i < p.size(); ++i) in[i] = p.kind[i] != dummyKind && p.position[i][1] < 0.15;
    ppe.assemble(v, solver.constants(), in, b, nullptr);
    const Eigen::MatrixXd A = Eigen::MatrixXd(ppe.matrix());
    REQUIRE(A.rows() > 10);
    CHECK((A - A.transpose()).cwiseAbs().maxCoeff() == 0.0);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
    CHECK(eig.eigenvalues().minCoeff() > 0);

    // The rows are assembled in parallel, each thread into its own buffer: any thread count gives the same
    // matrix and right-hand side bit for bit (the suite runs its tests on one thread each, so this is where the
    // parallel path is checked).
#ifdef _OPENMP
    const int threadsBefore = omp_get_max_threads();
    for (int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        PressurePoisson<2> again(s.solution);
        again.assemble(v, solver.constants(), in, b, nullptr);
        INFO(threads << " threads");
        const Eigen::SparseMatrix<double>& B = again.matrix();
        REQUIRE(B.nonZeros() == ppe.matrix().nonZeros());
        CHECK(std::equal(B.outerIndexPtr(), B.outerIndexPtr() + B.outerSize() + 1, ppe.matrix().outerIndexPtr()));
        CHECK(std::equal(B.innerIndexPtr(), B.innerIndexPtr() + B.nonZeros(), ppe.matrix().innerIndexPtr()));
        CHECK(std::equal(B.valuePtr(), B.valuePtr() + B.nonZeros(), ppe.matrix().valuePtr()));
        CHECK(again.rhs() == ppe.rhs());
    }
    omp_set_num_threads(threadsBefore);
#endif

    // Each CG preconditioner reaches the direct solution; the incomplete factorisations in fewer iterations
    // than the diagonal one.
    const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(A.rows(), 1.0, 2.0);
    const Eigen::VectorXd exact = A.llt().solve(rhs);
    std::map<std::string, int> iterations;
    for (const char* pc : {"IC0", "incompleteCholesky", "diagonal"}) {
        SolutionSettings settings;
        settings.preconditioner = pc, settings.tolerance = 1e-12;
        SymmetricSolver solver(settings);
        Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
        const SolveResult r = solver.solve(ppe.matrix(), rhs, x);
        INFO(pc);
        CHECK(r.converged);
        CHECK((x - exact).norm() <= 1e-9 * exact.norm());
        iterations[pc] = r.iterations;
    }
    CHECK(iterations["IC0"] < iterations["diagonal"]);
    CHECK(iterations["incompleteCholesky"] < iterations["diagonal"]);
}

TEST_CASE("IC(0) of a tridiagonal matrix is its exact Cholesky factor", "[unit][pressure]") {
    // No fill arises in the Cholesky factor of a tridiagonal matrix, so the preconditioner solves exactly.
    const int n = 50;
    Eigen::SparseMatrix<double> A(n, n);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {
        t.emplace_back(i, i, 2.5 + 0.01 * i);
        if (i > 0) t.emplace_back(i, i - 1, -1.0 - 0.002 * i), t.emplace_back(i - 1, i, -1.0 - 0.002 * i);
    }
    A.setFromTriplets(t.begin(), t.end());
    const ZeroFillIncompleteCholesky ic0(A);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 3.0);
    const Eigen::VectorXd x = ic0.solve(b);
    CHECK((A * x - b).norm() <= 1e-12 * b.norm());
}

TEST_CASE("IC(0) reproduces the matrix on its own pattern, and one factorisation serves several right-hand sides",
          "[unit][pressure]") {
    // An M-matrix with the PPE's structure: a 2D lattice, every node coupled to the nodes within 2.1 spacings
    // (20 neighbours, as Eq. 13 with r_e = 2.1), weights r_e/r - 1, and a small diagonal excess (the compressible
    // term of Eq. 11). IC(0) is defined by (L L^T)_ij = a_ij wherever a_ij != 0.
    const int side = 14, n = side * side;
    std::vector<Eigen::Triplet<double>> t;
    for (int a = 0; a < n; ++a) {
        double diag = 0.05;
        for (int b = 0; b < n; ++b) {
            const double dx = a % side - b % side, dy = a / side - b / side, r = std::hypot(dx, dy);
            if (b == a || r >= 2.1) continue;
            const double w = 2.1 / r - 1.0;
            t.emplace_back(a, b, -w), diag += w;
        }
        t.emplace_back(a, a, diag);
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    const ZeroFillIncompleteCholesky ic0(A);
    const Eigen::SparseMatrix<double> L = ic0.lowerFactor();
    const Eigen::MatrixXd LLt = Eigen::MatrixXd(L) * Eigen::MatrixXd(L).transpose();
    double worst = 0;
    for (int k = 0; k < A.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
            worst = std::max(worst, std::abs(LLt(it.row(), it.col()) - it.value()));
    CHECK(worst <= 1e-12 * A.diagonal().maxCoeff());
    CHECK((Eigen::MatrixXd(L).triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff()) == 0.0);

    // compute once, solve twice: the same bits as two separate solve(A, b, x)
    SolutionSettings settings;
    settings.preconditioner = "IC0", settings.tolerance = 1e-10;
    SymmetricSolver once(settings), each(settings);
    const Eigen::VectorXd b1 = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0), b2 = Eigen::VectorXd::LinSpaced(n, -3.0, 1.0);
    Eigen::VectorXd x1 = Eigen::VectorXd::Zero(n), x2 = x1, y1 = x1, y2 = x1;
    once.compute(A);
    const SolveResult r1 = once.solve(b1, x1), r2 = once.solve(b2, x2);
    each.solve(A, b1, y1), each.solve(A, b2, y2);
    CHECK(r1.converged);
    CHECK(r2.converged);
    CHECK((x1 - y1).cwiseAbs().maxCoeff() == 0.0);
    CHECK((x2 - y2).cwiseAbs().maxCoeff() == 0.0);
    CHECK((A * x2 - b2).norm() <= 1e-9 * b2.norm());
}

TEST_CASE("hydrostatic start: one step keeps particles still and pressure positive", "[unit][solver]") {
    auto files = mmps::test::damBreakDictionaries();
    files["system/generateDict"] = "spacing: 0.02\ndomain: {min: [0, 0], max: [0.4, 0.5]}\nregions:\n"
                                   "  - {type: box, min: [0, 0], max: [0.4, 0.4], phase: water}\n";
    CaseFixture c(files);
    const CaseSettings s = readCase(c.dir());
    SemiImplicitSolver<2> solver(s, generateParticles<2>(s.generate, latticeBox(s.generate, s.schemes)), 0.0);
    CHECK(solver.models().freeSurface);
    CHECK(solver.models().viscosity);
    for (int k = 0; k < 5; ++k) solver.advance(1e-3);
    const ParticleSet<2>& p = solver.particles();
    double umax = 0, pBottom = 0;
    int nBottom = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.kind[i] == fluidKind) umax = std::max(umax, norm(p.velocity[i]));
        if (p.kind[i] == wallKind && p.position[i][1] < 0 && std::abs(p.position[i][0] - 0.2) < 0.1)
            pBottom += p.pressure[i], ++nBottom;
    }
    REQUIRE(nBottom > 0);
    CHECK(umax < 0.01 * std::sqrt(9.81 * 0.4));
    // wall pressure one spacing below the lowest fluid row: rho g H, H = 0.4; within 5 % after 5 steps
    CHECK(pBottom / nBottom == Approx(1000 * 9.81 * 0.4).epsilon(0.05));
}

namespace {
// Least-squares slope and mean of p against y over the fluid particles of ps (`field`: one value per particle).
struct LinearFit { double slope, mean; };
LinearFit fluidFit(const ParticleSet<2>& ps, const std::vector<double>& field) {
    double my = 0, mp = 0, syy = 0, syp = 0;
    int count = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == fluidKind) my += ps.position[i][1], mp += field[i], ++count;
    my /= count, mp /= count;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == fluidKind) {
            const double dy = ps.position[i][1] - my;
            syy += dy * dy, syp += dy * (field[i] - mp);
        }
    return {syp / syy, mp};
}
} // namespace

// compressibility.restState: equilibrium. A closed box filled with a compressible liquid: the rest pressure is the
// hydrostatic column (the first PPE pass alone gives 87 % of rho g at this spacing), and the run starts at rest,
// where the lattice start (P = 0 unstressed) first compresses under its own weight.
TEST_CASE("rest pressure: a closed compressible column starts in hydrostatic equilibrium", "[unit][solver]") {
    auto files = mmps::test::damBreakDictionaries();
    files["system/generateDict"] = "spacing: 0.04\ndomain: {min: [0, 0], max: [1, 2]}\nregions:\n"
                                   "  - {type: box, min: [0, 0], max: [1, 2], phase: water}\n";
    files["constant/physicalProperties"] = "gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1.0e-3, compressible: true}\n";
    auto maxSpeedAfterSteps = [&](const std::string& restState, LinearFit* rest) {
        files["system/mpsSchemes"] = "gamma: 0.01\ncompressibility: {term: mixed, densityVariation: 0.01, restState: " +
                                     restState + "}\n";
        CaseFixture c(files);
        const CaseSettings s = readCase(c.dir());
        SemiImplicitSolver<2> solver(s, generateParticles<2>(s.generate, latticeBox(s.generate, s.schemes)), 0.0);
        CHECK(solver.models().restPressure == (restState == "equilibrium"));
        const ParticleSet<2>& p = solver.particles();
        if (rest) {
            REQUIRE(p.restPressure.size() == p.size());
            *rest = fluidFit(p, p.restPressure);
        }
        for (int k = 0; k < 40; ++k) solver.advance(2e-3);
        double umax = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p.kind[i] == fluidKind) umax = std::max(umax, norm(p.velocity[i]));
        return umax;
    };
    LinearFit rest{0, 0};
    const double uEquilibrium = maxSpeedAfterSteps("equilibrium", &rest);
    const double uLattice = maxSpeedAfterSteps("lattice", nullptr);
    // least-squares slope dP/dy of the rest pressure against -rho g
    CHECK(rest.slope == Approx(-1000 * 9.81).epsilon(0.01));
    // the closed box keeps the level of the first pass: mean pressure near 0 (not the 1e4-1e5 Pa of a free level)
    CHECK(std::abs(rest.mean) < 0.05 * 1000 * 9.81 * 2);
    INFO("max speed after 40 steps: equilibrium " << uEquilibrium << ", lattice " << uLattice);
    CHECK(uEquilibrium < 0.2 * uLattice);
}

TEST_CASE("the rest pressure and the pressure acceleration survive the VTU round trip", "[unit][io]") {
    ParticleSet<2> ps;
    for (int i = 0; i < 10; ++i) ps.add(Vec<2>{{0.01 * i, 0}}, Vec<2>::zero(), 0, 0);
    CaseFixture c(std::map<std::string, std::string>{});
    std::filesystem::create_directories(c.dir());
    const std::string file = c.dir() + "/particles.vtu";
    writeParticles<2>(file, ps, 0);
    CHECK(readParticles<2>(file).restPressure.empty());
    for (int i = 0; i < 10; ++i) ps.restPressure.push_back(100.0 * i + 0.125);
    writeParticles<2>(file, ps, 0);
    CHECK(readParticles<2>(file).restPressure == ps.restPressure);
    CHECK(readParticles<2>(file).pressureAcceleration.empty());
    for (int i = 0; i < 10; ++i) ps.pressureAcceleration.push_back(Vec<2>{{-0.25 * i, 9.81 + 1e-3 * i}});
    writeParticles<2>(file, ps, 0);
    const ParticleSet<2> back = readParticles<2>(file);
    REQUIRE(back.pressureAcceleration.size() == ps.size());
    for (int i = 0; i < 10; ++i)
        for (int k = 0; k < 2; ++k) CHECK(back.pressureAcceleration[i][k] == ps.pressureAcceleration[i][k]);
}

// compressibility.acousticDamping: the same column started from the lattice rings with its acoustic mode (period
// 4 L / C_s = 0.18 s here); with the damping ratio 1 of its lowest mode the ringing is gone within two periods,
// and the column settles at the same hydrostatic pressure.
TEST_CASE("acoustic damping: the closed column's acoustic mode dies out, its hydrostatic state stays", "[unit][solver]") {
    auto files = mmps::test::damBreakDictionaries();
    files["system/generateDict"] = "spacing: 0.04\ndomain: {min: [0, 0], max: [1, 2]}\nregions:\n"
                                   "  - {type: box, min: [0, 0], max: [1, 2], phase: water}\n";
    files["constant/physicalProperties"] = "gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1.0e-3, compressible: true}\n";
    struct Result { double umax, slope; };
    auto run = [&](double xi) {
        files["system/mpsSchemes"] = "gamma: 0.01\ncompressibility: {term: mixed, densityVariation: 0.01, acousticDamping: " +
                                     std::to_string(xi) + "}\n";
        CaseFixture c(files);
        const CaseSettings s = readCase(c.dir());
        SemiImplicitSolver<2> solver(s, generateParticles<2>(s.generate, latticeBox(s.generate, s.schemes)), 0.0);
        CHECK(solver.models().acousticDamping == (xi > 0));
        Result r{0, 0};
        for (int k = 0; k < 200; ++k) {
            solver.advance(2e-3);
            if (k < 150) continue;  // the last 0.1 s
            // the column's mode moves the fluid as a whole: its mean vertical velocity
            double vy = 0;
            int count = 0;
            for (std::size_t i = 0; i < solver.particles().size(); ++i)
                if (solver.particles().kind[i] == fluidKind) vy += solver.particles().velocity[i][1], ++count;
            r.umax = std::max(r.umax, std::abs(vy / count));
        }
        r.slope = fluidFit(solver.particles(), solver.particles().pressure).slope;
        return r;
    };
    const Result undamped = run(0), damped = run(1);
    INFO("largest mean vertical velocity over t = 0.3-0.4 s: undamped " << undamped.umax << ", damped " << damped.umax
         << "; pressure slope " << undamped.slope << ", " << damped.slope);
    CHECK(damped.umax < 0.2 * undamped.umax);
    CHECK(damped.slope == Approx(-1000 * 9.81).epsilon(0.03));
}

TEST_CASE("jitter moves fluid particles off the lattice by at most jitter l0, reproducibly", "[unit][generate]") {
    auto files = mmps::test::damBreakDictionaries();
    auto generate = [&](const std::string& extra) {
        files["system/generateDict"] = "spacing: 0.02\ndomain: {min: [0, 0], max: [0.4, 0.3]}\n" + extra +
                                       "regions:\n  - {type: box, min: [0, 0], max: [0.1, 0.2], phase: water}\n";
        CaseFixture c(files);
        const CaseSettings s = readCase(c.dir());
        return generateParticles<2>(s.generate, latticeBox(s.generate, s.schemes));
    };
    const ParticleSet<2> lattice = generate(""), a = generate("jitter: 0.01\n"), b = generate("jitter: 0.01\n"),
                         other = generate("jitter: 0.01\njitterSeed: 7\n");
    REQUIRE(a.size() == lattice.size());
    double largest = 0, otherDifference = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (int k = 0; k < 2; ++k) {
            const double d = std::abs(a.position[i][k] - lattice.position[i][k]);
            if (a.kind[i] != fluidKind) CHECK(d == 0.0);  // walls and dummies stay on the lattice
            largest = std::max(largest, d);
            CHECK(a.position[i][k] == b.position[i][k]);
            otherDifference = std::max(otherDifference, std::abs(a.position[i][k] - other.position[i][k]));
        }
    }
    CHECK(largest <= 0.01 * 0.02);
    CHECK(largest > 0.005 * 0.02);
    CHECK(otherDifference > 0);
}
