#include "output/CsvFile.hpp"

#include "core/Error.hpp"

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace mmps {

std::string writePostProcessingCsv(const std::string& caseDir, const std::string& name, const std::string& header,
                                   const std::string& rows) {
    const fs::path dir = fs::path(caseDir) / "postProcessing";
    std::error_code ec;
    fs::create_directories(dir, ec);
    const fs::path file = dir / (name + ".csv"), tmp = dir / (name + ".csv.tmp");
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

} // namespace mmps
