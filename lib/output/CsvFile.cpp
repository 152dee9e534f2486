#include "output/CsvFile.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "output/ParticleIO.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace mmps {

namespace {
bool sameTime(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// The times of a time-first CSV's rows (the header line left out where it starts with "time").
std::vector<double> rowTimes(std::istream& in) {
    std::vector<double> times;
    std::string line;
    while (std::getline(in, line)) {
        char* end = nullptr;
        const double t = std::strtod(line.c_str(), &end);
        if (end != line.c_str()) times.push_back(t);
    }
    return times;
}

// An existing time-first CSV's rows that a new write of rows at `newTimes` would lose: those whose time is not one
// of the case's written times (a function object's in-run record), and those at written times outside newTimes
// (a utility run before on more times than this one's -time).
struct LostRows { int between = 0, otherTimes = 0; };
LostRows rowsLost(const fs::path& file, const std::string& caseDir, const std::vector<double>& newTimes) {
    std::ifstream in(file);
    std::string header;
    if (!std::getline(in, header) || header.rfind("time", 0) != 0) return {};
    const auto written = listTimes(caseDir);
    LostRows lost;
    for (double t : rowTimes(in)) {
        bool isWritten = false, isNew = false;
        for (const auto& w : written) isWritten = isWritten || sameTime(w.second, t);
        for (double n : newTimes) isNew = isNew || sameTime(n, t);
        if (!isWritten) ++lost.between;
        else if (!isNew) ++lost.otherTimes;
    }
    return lost;
}
} // namespace

std::string writePostProcessingCsv(const std::string& caseDir, const std::string& name, const std::string& header,
                                   const std::string& rows) {
    const fs::path dir = fs::path(caseDir) / "postProcessing";
    std::error_code ec;
    fs::create_directories(dir, ec);
    fs::path file = dir / (name + ".csv");
    if (fs::exists(file)) {
        std::istringstream newRows(rows);
        const std::vector<double> newTimes = rowTimes(newRows);
        const LostRows lost = rowsLost(file, caseDir, newTimes);
        if (lost.between > 0) {
            log::warning(file.string() + " has " + std::to_string(lost.between) + " rows between the written times (a function "
                         "object's in-run record), which this utility cannot recompute: kept it, writing " + name +
                         "_writtenTimes.csv instead");
            file = dir / (name + "_writtenTimes.csv");
        } else if (lost.otherTimes > 0 && !newTimes.empty()) {
            // as OpenFOAM's postProcess -time writes beside the full run's results, not over them
            const std::string times = timeName(newTimes.front()) +
                                      (sameTime(newTimes.front(), newTimes.back()) ? "" : "-" + timeName(newTimes.back()));
            log::warning(file.string() + " has " + std::to_string(lost.otherTimes) + " rows at written times that this "
                         "selection (-time) does not cover: kept it, writing " + name + "_" + times + ".csv instead");
            file = dir / (name + "_" + times + ".csv");
        }
    }
    const fs::path tmp = fs::path(file.string() + ".tmp");
    {
        std::ofstream out(tmp);
        out << header << '\n' << rows;
        out.flush();
        if (!out) throw SolverError("cannot write '" + tmp.string() + "' (disk full or directory not writable?)");
    }
    fs::rename(tmp, file, ec);
    if (ec) throw SolverError("cannot move '" + tmp.string() + "' to '" + file.string() + "': " + ec.message());
    return file.string();
}

std::string supersededName(const std::string& path) {
    std::string to = path + ".superseded";
    for (int k = 2; fs::exists(to); ++k) to = path + ".superseded." + std::to_string(k);
    return to;
}

void keepSupersededRows(const std::string& file, long droppedRows) {
    if (droppedRows <= 0) return;
    const std::string to = supersededName(file);
    std::error_code ec;
    fs::copy_file(file, to, ec);
    if (ec) throw SolverError("cannot keep " + file + " as " + to + " before the restart drops its later rows: " + ec.message());
    log::info("  kept " + fs::path(file).filename().string() + " as it was in " + fs::path(to).filename().string() + ": " +
              "the restart drops its " + std::to_string(droppedRows) + " rows after the start");
}

} // namespace mmps
