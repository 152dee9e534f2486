#include "output/RunState.hpp"

#include "core/Error.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace mmps {

namespace {
// 17 significant digits: a double survives the text round trip exactly.
std::string exact(double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}
} // namespace

const FunctionState* RunState::function(const std::string& name) const {
    for (const FunctionState& f : functions)
        if (f.name == name) return &f;
    return nullptr;
}

void writeRunState(const std::string& timeDir, const RunState& s) {
    const fs::path dir = fs::path(timeDir) / "uniform";
    const fs::path file = dir / "time", tmp = dir / "time.tmp";
    std::error_code ec;
    fs::create_directories(dir, ec);
    {
        std::ofstream out(tmp);
        out << "# mmps run state at this time (read by a restart; do not edit)\n";
        out << "time: " << exact(s.time) << "\nstep: " << s.step << "\npressureScale: " << exact(s.pressureScale) << '\n';
        if (s.writeInterval > 0) out << "nextWrite: " << exact(s.nextWrite) << "\nwriteInterval: " << exact(s.writeInterval) << '\n';
        out << "initialPhaseVolume: [";
        for (std::size_t k = 0; k < s.initialPhaseVolume.size(); ++k) out << (k ? ", " : "") << exact(s.initialPhaseVolume[k]);
        out << "]\nfunctions:";
        if (s.functions.empty()) out << " {}";
        out << '\n';
        for (const FunctionState& f : s.functions) {
            out << "  " << f.name << ":\n    nextTime: " << exact(f.nextTime) << "\n    reference: " << exact(f.reference)
                << "\n    haveReference: " << (f.haveReference ? "true" : "false")
                << "\n    nextLabel: " << f.tracker.nextLabel
                << "\n    bubbles:" << (f.tracker.labels.empty() ? " []" : "") << '\n';
            for (std::size_t b = 0; b < f.tracker.labels.size(); ++b) {
                out << "      - {label: " << f.tracker.labels[b] << ", ids: [";
                for (std::size_t p = 0; p < f.tracker.ids[b].size(); ++p) out << (p ? "," : "") << f.tracker.ids[b][p];
                out << "]}\n";
            }
        }
        out.flush();
        if (!out) throw SolverError("cannot write '" + tmp.string() + "' (disk full or directory not writable?); earlier results are intact");
    }
    fs::rename(tmp, file, ec);
    if (ec) throw SolverError("cannot move '" + tmp.string() + "' to '" + file.string() + "': " + ec.message());
}

bool readRunState(const std::string& timeDir, RunState& s) {
    const fs::path file = fs::path(timeDir) / "uniform" / "time";
    if (!fs::exists(file)) return false;
    try {
        const YAML::Node n = YAML::LoadFile(file.string());
        s = RunState{};
        s.time = n["time"].as<double>();
        s.step = n["step"].as<long>();
        s.pressureScale = n["pressureScale"].as<double>();
        s.initialPhaseVolume = n["initialPhaseVolume"].as<std::vector<double>>();
        if (n["nextWrite"] && n["writeInterval"])
            s.nextWrite = n["nextWrite"].as<double>(), s.writeInterval = n["writeInterval"].as<double>();
        for (const auto& kv : n["functions"]) {
            FunctionState f;
            f.name = kv.first.as<std::string>();
            f.nextTime = kv.second["nextTime"].as<double>();
            if (kv.second["reference"]) f.reference = kv.second["reference"].as<double>();
            // files before 2026-12-22 wrote no flag: a reference of 0 there was one not yet taken
            f.haveReference = kv.second["haveReference"] ? kv.second["haveReference"].as<bool>() : f.reference != 0;
            f.tracker.nextLabel = kv.second["nextLabel"].as<int>();
            for (const auto& b : kv.second["bubbles"]) {
                f.tracker.labels.push_back(b["label"].as<int>());
                f.tracker.ids.push_back(b["ids"].as<std::vector<std::int64_t>>());
            }
            s.functions.push_back(std::move(f));
        }
    } catch (const YAML::Exception& e) {
        throw InputError(file.string(), "", e.mark.line >= 0 ? e.mark.line + 1 : 0,
                         std::string("corrupt run state (") + e.what() +
                             "); delete this time directory to restart from the one before, or set startFrom: startTime");
    }
    return true;
}

} // namespace mmps
