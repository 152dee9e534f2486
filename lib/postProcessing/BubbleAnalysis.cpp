#include "postProcessing/BubbleAnalysis.hpp"

#include "core/Error.hpp"
#include "neighbours/CellGrid.hpp"
#include "output/ParticleIO.hpp"

#include <vtkAppendPolyData.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkContourFilter.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkMassProperties.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkStripper.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <numeric>

namespace mmps {
namespace {

int findRoot(std::vector<int>& parent, int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
}

// Closed or open polylines of a 2D contour: enclosed area (holes subtracted) and length.
struct Loop {
    std::vector<std::array<double, 2>> points;
    double signedArea = 0;
    bool closed = false;
};

bool insideLoop(const Loop& loop, double x, double y) {
    bool in = false;
    const auto& p = loop.points;
    for (std::size_t a = 0, b = p.size() - 1; a < p.size(); b = a++) {
        if ((p[a][1] > y) != (p[b][1] > y) && x < (p[b][0] - p[a][0]) * (y - p[a][1]) / (p[b][1] - p[a][1]) + p[a][0])
            in = !in;
    }
    return in;
}

void measureContour2D(vtkPolyData* lines, double h, double& area, double& perimeter) {
    vtkNew<vtkStripper> stripper;
    stripper->SetInputData(lines);
    stripper->JoinContiguousSegmentsOn();
    stripper->Update();
    vtkPolyData* strips = stripper->GetOutput();
    // The stripper can leave one loop in several open polylines (a Rayleigh-Taylor layer's loop of 2800 segments came
    // out as two, of 2002 and 822 points, and being open both were left out of the area): join the pieces that share
    // an end point, so that every loop is closed.
    std::vector<std::vector<vtkIdType>> pieces;
    {
        vtkCellArray* cells = strips->GetLines();
        vtkNew<vtkIdList> ids;
        for (cells->InitTraversal(); cells->GetNextCell(ids);) {
            std::vector<vtkIdType> piece(ids->GetPointer(0), ids->GetPointer(0) + ids->GetNumberOfIds());
            if (piece.size() >= 2) pieces.push_back(std::move(piece));
        }
    }
    for (std::size_t a = 0; a < pieces.size(); ++a) {
        auto& pa = pieces[a];
        while (pa.front() != pa.back()) {  // open: splice in the next piece that shares one of its ends
            std::size_t b = a + 1;
            const auto shares = [&](const std::vector<vtkIdType>& p) {
                return p.front() == pa.back() || p.back() == pa.back() || p.front() == pa.front() || p.back() == pa.front();
            };
            while (b < pieces.size() && !(pieces[b].front() != pieces[b].back() && shares(pieces[b]))) ++b;
            if (b == pieces.size()) break;
            std::vector<vtkIdType> pb = std::move(pieces[b]);
            pieces.erase(pieces.begin() + std::ptrdiff_t(b));
            if (pb.back() == pa.back() || pb.front() == pa.front()) std::reverse(pb.begin(), pb.end());
            if (pb.front() == pa.back()) pa.insert(pa.end(), pb.begin() + 1, pb.end());
            else pa.insert(pa.begin(), pb.begin(), pb.end() - 1);
        }
    }
    std::vector<Loop> loops;
    perimeter = 0;
    for (const auto& piece : pieces) {
        Loop loop;
        for (vtkIdType id : piece) {
            double x[3];
            strips->GetPoint(id, x);
            loop.points.push_back({x[0], x[1]});
        }
        if (piece.front() == piece.back()) loop.points.pop_back();  // closed by its ids: the gap below is 0
        if (loop.points.size() < 2) continue;
        for (std::size_t k = 1; k < loop.points.size(); ++k)
            perimeter += std::hypot(loop.points[k][0] - loop.points[k - 1][0], loop.points[k][1] - loop.points[k - 1][1]);
        const auto& first = loop.points.front();
        const auto& last = loop.points.back();
        const double gap = std::hypot(first[0] - last[0], first[1] - last[1]);
        loop.closed = gap < 2.0 * h;
        if (loop.closed) perimeter += gap;
        for (std::size_t a = 0, b = loop.points.size() - 1; a < loop.points.size(); b = a++)
            loop.signedArea += 0.5 * (loop.points[b][0] * loop.points[a][1] - loop.points[a][0] * loop.points[b][1]);
        loops.push_back(std::move(loop));
    }
    // A loop inside an odd number of others is a hole (liquid enclosed by the bubble).
    area = 0;
    for (std::size_t a = 0; a < loops.size(); ++a) {
        if (!loops[a].closed) continue;
        int depth = 0;
        for (std::size_t b = 0; b < loops.size(); ++b)
            if (b != a && loops[b].closed && insideLoop(loops[b], loops[a].points[0][0], loops[a].points[0][1])) ++depth;
        area += (depth % 2 ? -1.0 : 1.0) * std::abs(loops[a].signedArea);
    }
}

// phi of the header on the grid nodes, scattered from the particles: each fluid particle adds its Gaussian to the
// nodes within r_s of it. The Gaussian factorises, exp(-9 r^2/r_s^2) = prod_k exp(-9 d_k^2/r_s^2), so a particle
// costs D (2 r_s/h + 1) exponentials instead of one per node within reach (the gather over the nodes' neighbours
// spent 8 % of a risingBubble3D step and a quarter of its coarse ctest's in exp and the neighbour search). The
// layers of nodes along the last axis are filled independently (in parallel) from the particles within r_s of them.
// Empty space (beside a free surface) counts as phase 0: the denominator is at least emptyFloor of the sum a full
// lattice of spacing l0 would give within the domain there, so that the contour of a phase beside empty space lies
// about half a spacing outside its last particles (0.09 l0 beyond the half-support line), not r_s out where the
// mean over the few fluid particles in reach is still 1. Where fluid fills the support (bubbles in a liquid, the
// disorder's +-2 % of the sum) the floor is not reached and phi is the fluid-only mean.
constexpr double emptyFloor = 0.9;

template <int D>
void samplePhaseField(const ParticleSet<D>& ps, const std::vector<int>& fluid, const std::vector<int>& clusterOf,
                      int cluster, const double* origin, const int* dims, double h, double rs, double l0,
                      const double* clipLo, const double* clipHi, double* phi) {
    constexpr int A = D - 1;  // layer axis
    const double rs2 = rs * rs, decay = -9.0 / rs2;
    const int reach = int(std::ceil(rs / h)) + 1;  // nodes per side within r_s, a bound
    // Particles within r_s of the grid, sorted along the layer axis, with their nodes' index range and 1D factors.
    std::vector<int> near;
    for (int i : fluid) {
        bool in = true;
        for (int k = 0; k < D && in; ++k)
            in = ps.position[i][k] > origin[k] - rs && ps.position[i][k] < origin[k] + (dims[k] - 1) * h + rs;
        if (in) near.push_back(i);
    }
    std::sort(near.begin(), near.end(), [&](int a, int b) { return ps.position[a][A] < ps.position[b][A]; });
    const int m = int(near.size()), width = 2 * reach + 1;
    std::vector<int> first(std::size_t(m) * D), count(std::size_t(m) * D);
    std::vector<double> dist2(std::size_t(m) * D * width), weight(std::size_t(m) * D * width);
    std::vector<double> along(m);
#pragma omp parallel for schedule(static)
    for (int q = 0; q < m; ++q) {
        const Vec<D>& x = ps.position[near[q]];
        along[q] = x[A];
        for (int k = 0; k < D; ++k) {
            const int lo = std::max(0, int(std::ceil((x[k] - rs - origin[k]) / h)));
            const int hi = std::min(dims[k] - 1, int(std::floor((x[k] + rs - origin[k]) / h)));
            const std::size_t q0 = (std::size_t(q) * D + k) * width;
            first[std::size_t(q) * D + k] = lo;
            count[std::size_t(q) * D + k] = std::max(0, std::min(hi - lo + 1, width));
            for (int a = 0; a < count[std::size_t(q) * D + k]; ++a) {
                const double d = origin[k] + (lo + a) * h - x[k];
                dist2[q0 + a] = d * d, weight[q0 + a] = std::exp(decay * d * d);
            }
        }
    }
    // The full lattice's sum at a node, per axis (it factorises too): the Gaussian's integral over the domain's
    // extent along that axis, over l0 (the lattice sum of a Gaussian this wide equals its integral to 1e-4).
    std::vector<double> fullAlong[3];
    for (int k = 0; k < D; ++k) {
        fullAlong[k].resize(dims[k]);
        for (int a = 0; a < dims[k]; ++a) {
            const double x = origin[k] + a * h;
            fullAlong[k][a] = std::sqrt(M_PI) * rs / 6.0 * (std::erf(3.0 * (clipHi[k] - x) / rs) - std::erf(3.0 * (clipLo[k] - x) / rs)) / l0;
        }
    }
    const int layer = D == 2 ? dims[0] : dims[0] * dims[1];
#pragma omp parallel
    {
        std::vector<double> num(static_cast<std::size_t>(layer)), den(static_cast<std::size_t>(layer));
#pragma omp for schedule(dynamic, 1)
        for (int l = 0; l < dims[A]; ++l) {
            std::fill(num.begin(), num.end(), 0.0), std::fill(den.begin(), den.end(), 0.0);
            const double z = origin[A] + l * h;
            const int begin = int(std::lower_bound(along.begin(), along.end(), z - rs) - along.begin());
            for (int q = begin; q < m && along[q] < z + rs; ++q) {
                const std::size_t qa = std::size_t(q) * D + A;
                const int a = l - first[qa];
                if (a < 0 || a >= count[qa]) continue;
                const double dA2 = dist2[qa * width + a], wA = weight[qa * width + a];
                const bool inCluster = clusterOf[near[q]] == cluster;
                const std::size_t q0 = std::size_t(q) * D * width;
                auto addRow = [&](int rowStart, double d2, double w) {  // nodes along axis 0
                    const int x0 = first[std::size_t(q) * D];
                    for (int b = 0; b < count[std::size_t(q) * D]; ++b) {
                        if (!(d2 + dist2[q0 + b] < rs2)) continue;
                        const double wx = w * weight[q0 + b];
                        den[rowStart + x0 + b] += wx;
                        if (inCluster) num[rowStart + x0 + b] += wx;
                    }
                };
                if constexpr (D == 2) {
                    addRow(0, dA2, wA);
                } else {
                    const std::size_t q1 = q0 + width;
                    const int y0 = first[std::size_t(q) * D + 1];
                    for (int b = 0; b < count[std::size_t(q) * D + 1]; ++b) {
                        const double d2 = dA2 + dist2[q1 + b];
                        if (d2 < rs2) addRow((y0 + b) * dims[0], d2, wA * weight[q1 + b]);
                    }
                }
            }
            for (int k = 0; k < layer; ++k) {
                // Nodes outside the domain (in or past its walls) are not fluid: the contour of a phase that touches
                // a wall closes there, instead of r_s into the wall where the fluid-only mean is still 1.
                const int idx[3] = {k % dims[0], D == 3 ? k / dims[0] : l, l};
                bool inside = true;
                for (int a = 0; a < D && inside; ++a) {
                    const double x = origin[a] + idx[a] * h;
                    inside = x >= clipLo[a] && x <= clipHi[a];
                }
                double full = fullAlong[A][l] * fullAlong[0][idx[0]];
                if constexpr (D == 3) full *= fullAlong[1][idx[1]];
                const double floorSum = emptyFloor * full;
                phi[std::size_t(l) * layer + k] = inside && den[k] > 0 ? num[k] / std::max(den[k], floorSum) : 0.0;
            }
        }
    }
}

} // namespace

template <int D>
std::vector<Bubble<D>> findBubbles(const ParticleSet<D>& ps, double l0, const Vec<D>& up, const BubbleSettings& s) {
    const int n = int(ps.size());
    std::vector<int> fluid;
    for (int i = 0; i < n; ++i)
        if (ps.kind[i] == fluidKind) fluid.push_back(i);
    if (fluid.empty()) return {};
    Vec<D> lo = ps.position[fluid[0]], hi = lo;
    for (int i : fluid)
        for (int k = 0; k < D; ++k) lo[k] = std::min(lo[k], ps.position[i][k]), hi[k] = std::max(hi[k], ps.position[i][k]);
    const double link = s.linkDistance * l0, rs = s.smoothingRadius * l0, h = s.gridSpacing * l0;
    const double margin = rs + 2 * h;
    // The search grid covers every particle (walls included) and the contouring margin around the fluid.
    Vec<D> gridLo = lo, gridHi = hi;
    for (int k = 0; k < D; ++k) gridLo[k] -= margin, gridHi[k] += margin;
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < D; ++k)
            gridLo[k] = std::min(gridLo[k], ps.position[i][k]), gridHi[k] = std::max(gridHi[k], ps.position[i][k]);

    // The domain: half a spacing inside the wall particles' centres (the generator's walls); no clip without walls.
    double clipLo[3] = {-1e300, -1e300, -1e300}, clipHi[3] = {1e300, 1e300, 1e300};
    Vec<D> wallLo, wallHi;
    bool walls = false;
    for (int i = 0; i < n; ++i) {
        if (ps.kind[i] != wallKind) continue;
        for (int k = 0; k < D; ++k) {
            wallLo[k] = walls ? std::min(wallLo[k], ps.position[i][k]) : ps.position[i][k];
            wallHi[k] = walls ? std::max(wallHi[k], ps.position[i][k]) : ps.position[i][k];
        }
        walls = true;
    }
    for (int k = 0; k < D && walls; ++k) clipLo[k] = wallLo[k] + 0.5 * l0, clipHi[k] = wallHi[k] - 0.5 * l0;

    // Connected sets of dispersed particles (union-find over pairs closer than the link distance).
    CellGrid<D> grid(gridLo, gridHi, std::max(link, rs));
    grid.build(ps.position);
    const CellGridView<D> view = grid.view();
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    auto dispersed = [&](int i) { return ps.kind[i] == fluidKind && ps.phase[i] == s.phase; };
    for (int i : fluid) {
        if (!dispersed(i)) continue;
        view.forEachNear(ps.position.data(), ps.position[i], link, [&](int j, const Vec<D>&, double) {
            if (j != i && dispersed(j)) parent[findRoot(parent, i)] = findRoot(parent, j);
        });
    }
    std::vector<int> clusterOf(n, -1), rootCluster(n, -1);
    std::vector<std::vector<int>> members;
    for (int i : fluid) {
        if (!dispersed(i)) continue;
        const int r = findRoot(parent, i);
        if (rootCluster[r] < 0) rootCluster[r] = int(members.size()), members.emplace_back();
        clusterOf[i] = rootCluster[r];
        members[rootCluster[r]].push_back(i);
    }

    std::vector<Bubble<D>> bubbles;
    for (std::size_t c = 0; c < members.size(); ++c) {
        Bubble<D> b;
        b.particles = int(members[c].size());
        Vec<D> bLo = ps.position[members[c][0]], bHi = bLo;
        for (int i : members[c]) {
            b.centroid += ps.position[i], b.velocity += ps.velocity[i];
            b.ids.push_back(ps.id[i]);
            for (int k = 0; k < D; ++k) bLo[k] = std::min(bLo[k], ps.position[i][k]), bHi[k] = std::max(bHi[k], ps.position[i][k]);
        }
        b.centroid = b.centroid * (1.0 / b.particles), b.velocity = b.velocity * (1.0 / b.particles);
        std::sort(b.ids.begin(), b.ids.end());

        // The smoothed indicator on a grid around the bubble, then its 0.5 iso-contour.
        int dims[3] = {1, 1, 1};
        double origin[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) {
            origin[k] = bLo[k] - margin;
            dims[k] = int(std::ceil((bHi[k] - bLo[k] + 2 * margin) / h)) + 1;
        }
        vtkNew<vtkImageData> image;
        image->SetDimensions(dims);
        image->SetOrigin(origin);
        image->SetSpacing(h, h, h);
        vtkNew<vtkDoubleArray> phi;
        phi->SetName("phi");
        phi->SetNumberOfTuples(vtkIdType(dims[0]) * dims[1] * dims[2]);
        samplePhaseField<D>(ps, fluid, clusterOf, int(c), origin, dims, h, rs, l0, clipLo, clipHi, phi->GetPointer(0));
        image->GetPointData()->SetScalars(phi);
        vtkNew<vtkContourFilter> contour;
        contour->SetInputData(image);
        contour->SetValue(0, 0.5);
        contour->Update();
        b.interface = vtkSmartPointer<vtkPolyData>::New();
        if constexpr (D == 2) {
            b.interface->DeepCopy(contour->GetOutput());
            measureContour2D(b.interface, h, b.volume, b.surface);
            b.circularity = b.surface > 0 ? 2.0 * std::sqrt(M_PI * b.volume) / b.surface : 0.0;
        } else {
            vtkNew<vtkTriangleFilter> triangles;
            triangles->SetInputConnection(contour->GetOutputPort());
            triangles->Update();
            b.interface->DeepCopy(triangles->GetOutput());
            vtkNew<vtkMassProperties> mass;
            mass->SetInputData(b.interface);
            mass->Update();
            b.volume = b.interface->GetNumberOfCells() > 0 ? mass->GetVolume() : 0.0;
            b.surface = b.interface->GetNumberOfCells() > 0 ? mass->GetSurfaceArea() : 0.0;
            b.circularity = b.surface > 0 ? std::cbrt(M_PI) * std::pow(6.0 * b.volume, 2.0 / 3.0) / b.surface : 0.0;
        }
        b.lower = 1e300, b.upper = -1e300;
        for (int m = 0; m < D; ++m) b.boxMin[m] = 1e300, b.boxMax[m] = -1e300;
        for (vtkIdType k = 0; k < b.interface->GetNumberOfPoints(); ++k) {
            double x[3];
            b.interface->GetPoint(k, x);
            double along = 0;
            for (int m = 0; m < D; ++m) {
                along += x[m] * up[m];
                b.boxMin[m] = std::min(b.boxMin[m], x[m]), b.boxMax[m] = std::max(b.boxMax[m], x[m]);
            }
            b.lower = std::min(b.lower, along), b.upper = std::max(b.upper, along);
        }
        if (b.interface->GetNumberOfPoints() == 0) {  // too small to contour: the particles' own extent
            b.lower = b.upper = dot(b.centroid, up);
            b.boxMin = b.boxMax = b.centroid;
        }
        bubbles.push_back(std::move(b));
    }
    std::stable_sort(bubbles.begin(), bubbles.end(),
                     [](const Bubble<D>& a, const Bubble<D>& b) { return a.particles > b.particles; });
    return bubbles;
}

template <int D>
void BubbleTracker<D>::assign(std::vector<Bubble<D>>& bubbles) {
    // Overlap (shared particle ids) of every (new, earlier) pair; greedy by overlap size.
    struct Pair { std::size_t overlap; int now, before; };
    std::vector<Pair> pairs;
    for (std::size_t a = 0; a < bubbles.size(); ++a)
        for (std::size_t b = 0; b < previousIds_.size(); ++b) {
            const auto& x = bubbles[a].ids;
            const auto& y = previousIds_[b];
            std::size_t shared = 0;
            for (std::size_t p = 0, q = 0; p < x.size() && q < y.size();) {
                if (x[p] < y[q]) ++p;
                else if (y[q] < x[p]) ++q;
                else ++shared, ++p, ++q;
            }
            if (shared > 0) pairs.push_back({shared, int(a), int(b)});
        }
    std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.overlap > b.overlap; });
    for (auto& b : bubbles) b.label = -1;
    std::vector<char> taken(previousIds_.size(), 0);
    for (const Pair& p : pairs)
        if (bubbles[p.now].label < 0 && !taken[p.before]) bubbles[p.now].label = previousLabels_[p.before], taken[p.before] = 1;
    for (auto& b : bubbles)  // bubbles are sorted by size: new ids follow size
        if (b.label < 0) b.label = nextLabel_++;
    std::stable_sort(bubbles.begin(), bubbles.end(), [](const Bubble<D>& a, const Bubble<D>& b) { return a.label < b.label; });
    previousIds_.clear(), previousLabels_.clear();
    for (const auto& b : bubbles) previousIds_.push_back(b.ids), previousLabels_.push_back(b.label);
}

template <int D>
vtkSmartPointer<vtkPolyData> mergedInterfaces(const std::vector<Bubble<D>>& bubbles) {
    vtkNew<vtkAppendPolyData> append;
    int inputs = 0;
    for (const auto& b : bubbles) {
        if (!b.interface || b.interface->GetNumberOfCells() == 0) continue;
        vtkNew<vtkPolyData> copy;
        copy->ShallowCopy(b.interface);
        vtkNew<vtkIntArray> label;
        label->SetName("bubble");
        label->SetNumberOfTuples(copy->GetNumberOfCells());
        label->FillValue(b.label);
        copy->GetCellData()->AddArray(label);
        append->AddInputData(copy);
        ++inputs;
    }
    auto out = vtkSmartPointer<vtkPolyData>::New();
    if (inputs == 0) return out;
    append->Update();
    out->DeepCopy(append->GetOutput());
    return out;
}

template <int D>
void writeInterfaces(const std::string& path, const std::vector<Bubble<D>>& bubbles) {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    // under a temporary name, then renamed, as particles.vtu: a run killed while writing leaves no truncated file
    const std::string tmp = path + ".tmp";
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(mergedInterfaces(bubbles));
    writer->SetDataModeToBinary();
    std::error_code ec;
    if (!writer->Write()) {
        std::filesystem::remove(tmp, ec);
        throw SolverError("cannot write " + path + " (disk full or directory not writable?)");
    }
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw SolverError("cannot move '" + tmp + "' to '" + path + "': " + ec.message());
    // the time series <folder>/interface.pvd for ParaView, beside <folder>/<time>/interface.vtp
    const std::filesystem::path p(path);
    writePvd(p.parent_path().parent_path().string(), p.filename().string());
}

template std::vector<Bubble<2>> findBubbles(const ParticleSet<2>&, double, const Vec<2>&, const BubbleSettings&);
template std::vector<Bubble<3>> findBubbles(const ParticleSet<3>&, double, const Vec<3>&, const BubbleSettings&);
template class BubbleTracker<2>;
template class BubbleTracker<3>;
template vtkSmartPointer<vtkPolyData> mergedInterfaces(const std::vector<Bubble<2>>&);
template vtkSmartPointer<vtkPolyData> mergedInterfaces(const std::vector<Bubble<3>>&);
template void writeInterfaces(const std::string&, const std::vector<Bubble<2>>&);
template void writeInterfaces(const std::string&, const std::vector<Bubble<3>>&);

} // namespace mmps
