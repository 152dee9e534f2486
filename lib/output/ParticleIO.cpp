#include "output/ParticleIO.hpp"

#include "core/Error.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <cstdint>
#include <iterator>
#include <set>

namespace fs = std::filesystem;

namespace mmps {

namespace {
int timeDigits = 6;
} // namespace

std::string timeName(double t, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, t);
    return buf;
}

std::string timeName(double t) { return timeName(t, timeDigits); }

int timePrecision(double endTime, double writeInterval) {
    int digits = 6;
    if (writeInterval > 0 && endTime > writeInterval)
        while (digits < 15 && timeName(endTime, digits) == timeName(endTime - writeInterval, digits)) ++digits;
    return digits;
}

void setTimePrecision(int digits) { timeDigits = digits; }

namespace {

// A point array of one double per particle.
vtkSmartPointer<vtkDoubleArray> scalarArray(const char* name, const std::vector<double>& values) {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfValues(vtkIdType(values.size()));
    for (vtkIdType i = 0; i < vtkIdType(values.size()); ++i) a->SetValue(i, values[std::size_t(i)]);
    return a;
}

// A point array of 3-vectors (the z component 0 in 2D), as ParaView expects of vectors.
template <int D>
vtkSmartPointer<vtkDoubleArray> vectorArray(const char* name, const std::vector<Vec<D>>& values) {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(vtkIdType(values.size()));
    for (vtkIdType i = 0; i < vtkIdType(values.size()); ++i) {
        double v[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) v[k] = values[std::size_t(i)][k];
        a->SetTuple(i, v);
    }
    return a;
}

void writeStamp(vtkFieldData* fd, const GenerationStamp& g) {
    if (!(g.spacing > 0)) return;
    auto doubles = [&](const char* name, const std::vector<double>& v) {
        vtkNew<vtkDoubleArray> a;
        a->SetName(name);
        for (double x : v) a->InsertNextValue(x);
        fd->AddArray(a);
    };
    doubles("spacing", {g.spacing});
    doubles("domainMin", g.domainMin), doubles("domainMax", g.domainMax);
    vtkNew<vtkIntArray> layers;
    layers->SetName("wallLayers");
    layers->InsertNextValue(g.wallLayers);
    fd->AddArray(layers);
    // The names as bytes, each closed by a newline: a string array would be ParaView's choice, but meshio (the
    // Python post-processing's reader) cannot read one.
    vtkNew<vtkUnsignedCharArray> phases;
    phases->SetName("phaseNames");
    for (const auto& name : g.phases) {
        for (char c : name) phases->InsertNextValue(static_cast<unsigned char>(c));
        phases->InsertNextValue('\n');
    }
    fd->AddArray(phases);
}

// The stamp of a file that has one (all of its arrays; a partial stamp is a corrupt file).
GenerationStamp readStamp(vtkFieldData* fd, const std::string& file) {
    GenerationStamp g;
    vtkDataArray* spacing = fd->GetArray("spacing");
    if (!spacing) return g;
    vtkDataArray *lo = fd->GetArray("domainMin"), *hi = fd->GetArray("domainMax"), *layers = fd->GetArray("wallLayers");
    vtkDataArray* phases = fd->GetArray("phaseNames");
    if (!lo || !hi || !layers || !phases || spacing->GetNumberOfTuples() != 1 || layers->GetNumberOfTuples() != 1 ||
        lo->GetNumberOfTuples() != hi->GetNumberOfTuples())
        throw InputError(file, "spacing", 0, "field data 'spacing', 'domainMin', 'domainMax', 'wallLayers' and "
                                             "'phaseNames' are incomplete; the file is corrupt: run mmpsGenerate again");
    g.spacing = spacing->GetTuple1(0);
    for (vtkIdType k = 0; k < lo->GetNumberOfTuples(); ++k) g.domainMin.push_back(lo->GetTuple1(k)), g.domainMax.push_back(hi->GetTuple1(k));
    g.wallLayers = int(layers->GetTuple1(0));
    std::string name;
    for (vtkIdType k = 0; k < phases->GetNumberOfTuples(); ++k) {
        const char c = char(int(phases->GetTuple1(k)));
        if (c == '\n') g.phases.push_back(name), name.clear();
        else name += c;
    }
    if (!(g.spacing > 0) || !std::isfinite(g.spacing))
        throw InputError(file, "spacing", 0, "field data 'spacing' is not a positive number; the file is corrupt");
    return g;
}

} // namespace

template <int D>
void writeParticles(const std::string& file, const ParticleSet<D>& ps, double time, const ExtraFields& extra) {
    const vtkIdType n = vtkIdType(ps.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(n);
    for (vtkIdType i = 0; i < n; ++i) {
        double x[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) x[k] = ps.position[i][k];
        points->SetPoint(i, x);
    }
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    // One vertex cell per particle, so that ParaView shows the particles in every representation.
    vtkNew<vtkCellArray> cells;
    cells->AllocateExact(n, n);
    for (vtkIdType i = 0; i < n; ++i) cells->InsertNextCell(1, &i);
    grid->SetCells(VTK_VERTEX, cells);

    vtkNew<vtkTypeInt64Array> id;
    id->SetName("id");
    id->SetNumberOfValues(n);
    vtkNew<vtkIntArray> phase, kind;
    phase->SetName("phase"), kind->SetName("kind");
    phase->SetNumberOfValues(n), kind->SetNumberOfValues(n);
    for (vtkIdType i = 0; i < n; ++i) {
        id->SetValue(i, ps.id[i]);
        phase->SetValue(i, ps.phase[i]);
        kind->SetValue(i, ps.kind[i]);
    }
    vtkPointData* pd = grid->GetPointData();
    pd->AddArray(id), pd->AddArray(phase), pd->AddArray(kind);
    pd->AddArray(vectorArray<D>("velocity", ps.velocity)), pd->AddArray(scalarArray("pressure", ps.pressure));
    // compressibility.restState: equilibrium, viscosity.pressurePredictor; kept for restarts
    if (ps.restPressure.size() == ps.size() && n > 0) pd->AddArray(scalarArray("restPressure", ps.restPressure));
    if (ps.pressureAcceleration.size() == ps.size() && n > 0)
        pd->AddArray(vectorArray<D>("pressureAcceleration", ps.pressureAcceleration));
    if (ps.ppeSolution.size() == ps.size() && n > 0) pd->AddArray(scalarArray("ppeSolution", ps.ppeSolution));
    if (ps.ppeSolutionBefore.size() == ps.size() && n > 0) pd->AddArray(scalarArray("ppeSolutionBefore", ps.ppeSolutionBefore));
    for (const auto& [name, values] : extra) pd->AddArray(scalarArray(name.c_str(), *values));
    vtkNew<vtkDoubleArray> timeValue;
    timeValue->SetName("TimeValue");
    timeValue->InsertNextValue(time);
    grid->GetFieldData()->AddArray(timeValue);
    vtkNew<vtkIntArray> dim;
    dim->SetName("dimension");
    dim->InsertNextValue(D);
    grid->GetFieldData()->AddArray(dim);
    writeStamp(grid->GetFieldData(), ps.generated);

    const std::string tmp = file + ".tmp";
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToBinary();
    writer->SetHeaderTypeToUInt64();
    if (writer->Write() != 1) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw SolverError("cannot write '" + file + "' (disk full or directory not writable?); earlier results are intact");
    }
    std::error_code ec;
    fs::rename(tmp, file, ec);
    if (ec) throw SolverError("cannot move '" + tmp + "' to '" + file + "': " + ec.message());
}

namespace {
// The bytes of the first `chars` characters of a base64 text (fewer when it is shorter or invalid).
std::vector<unsigned char> decodeBase64(const std::string& text, std::size_t chars) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<unsigned char> out;
    const std::size_t n = std::min(chars, text.size()) / 4 * 4;
    for (std::size_t i = 0; i < n; i += 4) {
        int v[4];
        for (int k = 0; k < 4; ++k) v[k] = value(text[i + k]);
        if (v[0] < 0 || v[1] < 0) break;
        out.push_back(static_cast<unsigned char>((v[0] << 2) | (v[1] >> 4)));
        if (v[2] < 0) break;
        out.push_back(static_cast<unsigned char>(((v[1] & 15) << 4) | (v[2] >> 2)));
        if (v[3] < 0) break;
        out.push_back(static_cast<unsigned char>(((v[2] & 3) << 6) | v[3]));
    }
    return out;
}

// VTK's XML reader trusts the structure of the file (an unknown DataArray type crashes it: found by
// tests/fuzz/fuzzVtu), so the element tree is checked first with VTK's own parser.
void checkVtuStructure(const std::string& file) {
    auto bad = [&](const std::string& what) {
        throw InputError(file, "", 0, what + "; not a particles.vtu of mmps (truncated or corrupt?)");
    };
    vtkNew<vtkXMLDataParser> parser;
    parser->SetFileName(file.c_str());
    parser->GlobalWarningDisplayOff();
    if (!parser->Parse()) bad("not well-formed XML");
    vtkXMLDataElement* root = parser->GetRootElement();
    if (!root || !root->GetName() || std::string(root->GetName()) != "VTKFile") bad("no <VTKFile> root element");
    const char* type = root->GetAttribute("type");
    if (!type || std::string(type) != "UnstructuredGrid") bad("VTKFile type is not UnstructuredGrid");
    vtkXMLDataElement* grid = root->FindNestedElementWithName("UnstructuredGrid");
    if (!grid) bad("no <UnstructuredGrid> element");
    if (grid->GetNumberOfNestedElements() < 1) bad("<UnstructuredGrid> holds no <Piece>");
    static const std::set<std::string> types = {"Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64",
                                                "UInt64", "Float32", "Float64", "String"};
    static const std::set<std::string> formats = {"ascii", "binary", "appended"};
    // Inline binary data starts with a base64 header (VTK's layout: UInt32 or UInt64 words): uncompressed, the
    // byte count; compressed, [blocks, block size, last block size, compressed sizes...]. VTK divides by the block
    // size unchecked (a zero one, e.g. read with the wrong header_type, is a crash: found by tests/fuzz/fuzzVtu).
    const char* headerTypeText = root->GetAttribute("header_type");
    const std::string headerType = headerTypeText ? headerTypeText : "UInt32";
    if (headerType != "UInt32" && headerType != "UInt64") bad("header_type '" + headerType + "' is not UInt32 or UInt64");
    const std::size_t word = headerType == "UInt64" ? 8 : 4;
    const char* compressorText = root->GetAttribute("compressor");
    const bool compressed = compressorText != nullptr;
    if (compressed && std::string(compressorText) != "vtkZLibDataCompressor" && std::string(compressorText) != "vtkLZ4DataCompressor" &&
        std::string(compressorText) != "vtkLZMADataCompressor")
        bad(std::string("unknown compressor '") + compressorText + "'");
    auto checkBinary = [&](const std::string& text, const std::string& label) {
        const std::size_t bytes = text.size() / 4 * 3;  // what the whole text decodes to, at most
        auto words = [&](std::size_t count) {          // the first `count` header words
            std::vector<std::uint64_t> out;
            const std::vector<unsigned char> d = decodeBase64(text, (count * word + 2) / 3 * 4);
            if (d.size() < count * word) bad(label + " has a truncated binary header");
            for (std::size_t k = 0; k < count; ++k) {
                std::uint64_t v = 0;
                for (std::size_t b = 0; b < word; ++b) v |= std::uint64_t(d[k * word + b]) << (8 * b);  // little endian
                out.push_back(v);
            }
            return out;
        };
        if (!compressed) {
            if (words(1)[0] > bytes) bad(label + " declares more data than it holds");
            return;
        }
        const std::vector<std::uint64_t> head = words(3);
        const std::uint64_t blocks = head[0], blockSize = head[1], lastSize = head[2];
        if (blocks == 0) return;
        if (blockSize == 0 || lastSize > blockSize || blocks > bytes) bad(label + " has a corrupt compression header");
        const std::vector<std::uint64_t> all = words(3 + std::size_t(blocks));
        std::uint64_t total = 0;
        for (std::size_t k = 3; k < all.size(); ++k) {
            total += all[k];
            // No compressor inflates a block by more than about 8000 (LZMA; zlib 1032): a larger declared size is
            // a corrupt header that would make VTK allocate it (a 550 GB request was found by fuzzVtu).
            const std::uint64_t size = k + 1 == all.size() && lastSize > 0 ? lastSize : blockSize;
            if (size > 8000 * all[k] + 4096) bad(label + " declares a block larger than its compressed data can hold");
        }
        if (total > bytes) bad(label + " declares more compressed data than it holds");
    };
    // Every DataArray: a known type and format, and a sane component count.
    std::vector<vtkXMLDataElement*> stack = {root};
    while (!stack.empty()) {
        vtkXMLDataElement* e = stack.back();
        stack.pop_back();
        for (int k = 0; k < e->GetNumberOfNestedElements(); ++k) stack.push_back(e->GetNestedElement(k));
        if (!e->GetName() || std::string(e->GetName()) != "DataArray") continue;
        const char* t = e->GetAttribute("type");
        const char* f = e->GetAttribute("format");
        const char* name = e->GetAttribute("Name");
        const std::string label = std::string("DataArray '") + (name ? name : "?") + "'";
        if (!t || !types.count(t)) bad(label + " has the unknown type '" + (t ? t : "") + "'");
        if (f && !formats.count(f)) bad(label + " has the unknown format '" + f + "'");
        int components = 1;
        if (e->GetAttribute("NumberOfComponents") && (!e->GetScalarAttribute("NumberOfComponents", components) ||
                                                      components < 1 || components > 64))
            bad(label + " has a bad NumberOfComponents");
    }
    // The inline data itself, from the file's text (VTK's parser skips it).
    {
        std::ifstream in(file, std::ios::binary);
        const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        for (std::size_t at = all.find("<DataArray"); at != std::string::npos; at = all.find("<DataArray", at + 1)) {
            const std::size_t close = all.find('>', at);
            if (close == std::string::npos) bad("a <DataArray> tag is not closed");
            const std::string tag = all.substr(at, close - at);
            if (tag.find("format=\"binary\"") == std::string::npos || tag.back() == '/') continue;
            const std::size_t end = all.find("</DataArray>", close);
            if (end == std::string::npos) bad("a <DataArray> is not closed");
            const std::size_t name = tag.find("Name=\"");
            const std::string label = "DataArray '" + (name == std::string::npos ? std::string("?")
                                                        : tag.substr(name + 6, tag.find('"', name + 6) - name - 6)) + "'";
            std::string text;
            for (std::size_t c = close + 1; c < end; ++c)
                if (!std::isspace(static_cast<unsigned char>(all[c]))) text += all[c];
            checkBinary(text, label);
        }
    }
    for (int k = 0; k < grid->GetNumberOfNestedElements(); ++k) {
        vtkXMLDataElement* piece = grid->GetNestedElement(k);
        if (!piece->GetName() || std::string(piece->GetName()) != "Piece") continue;
        vtkIdType points = -1, cells = -1;
        if (!piece->GetScalarAttribute("NumberOfPoints", points) || points < 0) bad("a <Piece> without a valid NumberOfPoints");
        if (!piece->GetScalarAttribute("NumberOfCells", cells) || cells < 0) bad("a <Piece> without a valid NumberOfCells");
        if (!piece->FindNestedElementWithName("Points")) bad("a <Piece> without <Points>");
    }
}
} // namespace

template <int D>
ParticleSet<D> readParticles(const std::string& file, double* time) {
    if (!fs::exists(file)) throw InputError(file, "", 0, "file not found; run mmpsGenerate first");
    checkVtuStructure(file);
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(file.c_str());
    reader->GlobalWarningDisplayOff();
    reader->Update();
    vtkUnstructuredGrid* grid = reader->GetOutput();
    if (reader->GetErrorCode() != 0 || !grid || !grid->GetPoints())
        throw InputError(file, "", 0, "not a readable VTK XML unstructured grid (truncated or corrupt, or a point array shorter than NumberOfPoints); write it again with mmpsGenerate or the solver");
    const vtkIdType n = grid->GetNumberOfPoints();
    vtkPointData* pd = grid->GetPointData();
    auto array = [&](const char* name, int components) {
        vtkDataArray* a = pd->GetArray(name);
        if (!a) throw InputError(file, name, 0, "point array is missing");
        if (a->GetNumberOfTuples() != n || a->GetNumberOfComponents() != components)
            throw InputError(file, name, 0,
                             "point array has " + std::to_string(a->GetNumberOfTuples()) + " tuples of " +
                                 std::to_string(a->GetNumberOfComponents()) + " components; expected " +
                                 std::to_string(n) + " of " + std::to_string(components));
        return a;
    };
    vtkDataArray *id = array("id", 1), *phase = array("phase", 1), *kind = array("kind", 1);
    vtkDataArray *velocity = array("velocity", 3), *pressure = array("pressure", 1);
    ParticleSet<D> ps;
    ps.resize(std::size_t(n));
    // A NaN or Inf in the state would surface steps later as a particle "leaving the domain" or a diverged PPE.
    auto finite = [&](const char* name, vtkIdType i, double v) {
        if (!std::isfinite(v))
            throw InputError(file, name, 0, "particle id " + std::to_string(ps.id[i]) + " (point " + std::to_string(i) +
                                                ") has a non-finite value; the file is corrupt: write it again with "
                                                "mmpsGenerate, or start from another time directory");
        return v;
    };
    for (vtkIdType i = 0; i < n; ++i) {
        double x[3], u[3];
        grid->GetPoint(i, x);
        velocity->GetTuple(i, u);
        ps.id[i] = std::int64_t(id->GetTuple1(i));
        for (int k = 0; k < D; ++k) ps.position[i][k] = finite("Points", i, x[k]), ps.velocity[i][k] = finite("velocity", i, u[k]);
        ps.phase[i] = int(phase->GetTuple1(i));
        ps.kind[i] = int(kind->GetTuple1(i));
        ps.pressure[i] = finite("pressure", i, pressure->GetTuple1(i));
        if (ps.kind[i] < 0 || ps.kind[i] > 2)
            throw InputError(file, "kind", 0, "particle " + std::to_string(ps.id[i]) + " has kind " +
                                                  std::to_string(ps.kind[i]) + "; expected 0, 1 or 2");
    }
    {  // ids are what restarts, tracking and the bubbles' histories follow
        std::vector<std::int64_t> ids = ps.id;
        std::sort(ids.begin(), ids.end());
        const auto twice = std::adjacent_find(ids.begin(), ids.end());
        if (twice != ids.end())
            throw InputError(file, "id", 0, "particle id " + std::to_string(*twice) + " is given to more than one "
                                            "particle; ids must be unique (write the file again with mmpsGenerate)");
    }
    // The optional arrays that a restart continues from (restState: equilibrium, viscosity.pressurePredictor).
    auto optionalScalar = [&](const char* name, std::vector<double>& field) {
        if (!pd->GetArray(name)) return;
        vtkDataArray* a = array(name, 1);
        field.resize(std::size_t(n));
        for (vtkIdType i = 0; i < n; ++i) field[i] = finite(name, i, a->GetTuple1(i));
    };
    optionalScalar("restPressure", ps.restPressure);
    optionalScalar("ppeSolution", ps.ppeSolution);               // pressure.initialGuess: extrapolated
    optionalScalar("ppeSolutionBefore", ps.ppeSolutionBefore);
    if (pd->GetArray("pressureAcceleration")) {
        vtkDataArray* acceleration = array("pressureAcceleration", 3);
        ps.pressureAcceleration.resize(std::size_t(n));
        for (vtkIdType i = 0; i < n; ++i) {
            double a[3];
            acceleration->GetTuple(i, a);
            for (int k = 0; k < D; ++k) ps.pressureAcceleration[i][k] = finite("pressureAcceleration", i, a[k]);
        }
    }
    double t = 0;
    if (vtkDataArray* a = grid->GetFieldData()->GetArray("TimeValue")) {
        // An empty TimeValue crashed here (found by tests/fuzz/fuzzVtu).
        if (a->GetNumberOfTuples() < 1 || !std::isfinite(a->GetTuple1(0)))
            throw InputError(file, "TimeValue", 0, "field array is empty or not a finite time");
        t = a->GetTuple1(0);
    }
    if (time) *time = t;
    ps.generated = readStamp(grid->GetFieldData(), file);
    return ps;
}

std::vector<std::pair<std::string, double>> listTimes(const std::string& dir, const std::string& file) {
    std::vector<std::pair<std::string, double>> times;
    if (!fs::is_directory(dir)) return times;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (!e.is_directory()) continue;
        const std::string name = e.path().filename().string();
        char* end = nullptr;
        const double t = std::strtod(name.c_str(), &end);
        if (end == name.c_str() || *end != '\0' || !std::isfinite(t)) continue;
        if (!fs::exists(e.path() / file)) continue;
        times.emplace_back(name, t);
    }
    std::sort(times.begin(), times.end(), [](auto& a, auto& b) { return a.second < b.second; });
    return times;
}

std::vector<std::pair<std::string, double>> selectTimes(const std::string& caseDir, const std::string& spec) {
    const auto all = listTimes(caseDir);
    if (all.empty())
        throw InputError("case '" + caseDir + "' has no time directory with a particles.vtu; run mmpsGenerate and mmpsSolver first");
    if (spec.empty()) return all;
    if (spec == "latestTime") return {all.back()};
    auto number = [&](const std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v))
            throw InputError("option -time: '" + text + "' is not a time; give latestTime, a list t1,t2 or a range a:b");
        return v;
    };
    std::vector<std::pair<std::string, double>> chosen;
    const auto colon = spec.find(':');
    if (colon != std::string::npos) {
        const std::string a = spec.substr(0, colon), b = spec.substr(colon + 1);
        const double from = a.empty() ? -1e300 : number(a), to = b.empty() ? 1e300 : number(b);
        for (const auto& t : all)
            if (t.second >= from - 1e-12 && t.second <= to + 1e-12) chosen.push_back(t);
    } else {
        std::size_t start = 0;
        while (start <= spec.size()) {
            const std::size_t comma = std::min(spec.find(',', start), spec.size());
            const double want = number(spec.substr(start, comma - start));
            bool found = false;
            for (const auto& t : all)
                if (std::abs(t.second - want) <= 1e-9 * std::max(1.0, std::abs(want))) chosen.push_back(t), found = true;
            if (!found) {  // name the written times on either side, so that the user can pick one
                std::string near;
                for (std::size_t k = 0; k < all.size(); ++k)
                    if (all[k].second > want || k + 1 == all.size()) {
                        if (k > 0 && all[k].second > want) near = all[k - 1].first + " and ";
                        near += all[k].first;
                        break;
                    }
                throw InputError("option -time: case '" + caseDir + "' has no time directory " + timeName(want) +
                                 "; nearest written: " + near + " (" + std::to_string(all.size()) +
                                 " written times from " + all.front().first + " to " + all.back().first + ")");
            }
            start = comma + 1;
        }
        std::sort(chosen.begin(), chosen.end(), [](auto& x, auto& y) { return x.second < y.second; });
    }
    if (chosen.empty()) throw InputError("option -time: no time directory of case '" + caseDir + "' lies in " + spec);
    return chosen;
}

std::string timeRangeText(const std::vector<std::string>& names) {
    if (names.empty()) return "";
    return names.front() + (names.size() > 1 ? " ... " + names.back() : "");
}

void writePvd(const std::string& dir, const std::string& file) {
    const std::string pvd = (fs::path(dir) / (fs::path(file).stem().string() + ".pvd")).string();
    const std::string tmp = pvd + ".tmp";
    {
        std::ofstream out(tmp);
        out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n";
        for (const auto& [name, t] : listTimes(dir, file))
            out << "    <DataSet timestep=\"" << timeName(t) << "\" group=\"\" part=\"0\" file=\"" << name << "/"
                << file << "\"/>\n";
        out << "  </Collection>\n</VTKFile>\n";
        if (!out) throw SolverError("cannot write '" + pvd + "'");
    }
    fs::rename(tmp, pvd);
}

template void writeParticles<2>(const std::string&, const ParticleSet<2>&, double, const ExtraFields&);
template void writeParticles<3>(const std::string&, const ParticleSet<3>&, double, const ExtraFields&);
template ParticleSet<2> readParticles<2>(const std::string&, double*);
template ParticleSet<3> readParticles<3>(const std::string&, double*);

} // namespace mmps
