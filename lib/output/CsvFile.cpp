#include "output/CsvFile.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "output/ParticleIO.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace mmps {

namespace {
// The number of rows of a time-first CSV whose time is not one of the case's written times.
int rowsBetweenWrittenTimes(const fs::path& file, const std::string& caseDir) {
    std::ifstream in(file);
    std::string line;
    if (!std::getline(in, line) || line.rfind("time", 0) != 0) return 0;
    const auto written = listTimes(caseDir);
    int between = 0;
    while (std::getline(in, line)) {
        char* end = nullptr;
        const double t = std::strtod(line.c_str(), &end);
        if (end == line.c_str()) continue;
        bool found = false;
        for (const auto& w : written) found = found || std::abs(w.second - t) <= 1e-9 * std::max(1.0, std::abs(t));
        between += !found;
    }
    return between;
}
} // namespace

std::string writePostProcessingCsv(const std::string& caseDir, const std::string& name, const std::string& header,
                                   const std::string& rows) {
    const fs::path dir = fs::path(caseDir) / "postProcessing";
    std::error_code ec;
    fs::create_directories(dir, ec);
    fs::path file = dir / (name + ".csv");
    if (fs::exists(file)) {
        const int between = rowsBetweenWrittenTimes(file, caseDir);
        if (between > 0) {
            log::warning(file.string() + " has " + std::to_string(between) + " rows between the written times (a function "
                         "object's in-run record), which this utility cannot recompute: kept it, writing " + name +
                         "_writtenTimes.csv instead");
            file = dir / (name + "_writtenTimes.csv");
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
