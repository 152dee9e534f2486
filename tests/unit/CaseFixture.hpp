// A throwaway case directory with given dictionary files, for tests.
#pragma once
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

namespace mmps::test {

inline std::map<std::string, std::string> damBreakDictionaries() {
    return {
        {"system/controlDict", "endTime: 0.01\ndeltaT: 0.001\nwriteInterval: 0.005\n"},
        {"system/mpsSchemes", "gamma: 0.01\n"},
        {"system/mpsSolution", "pressure: {solver: CG, tolerance: 1.0e-10}\n"},
        {"system/generateDict",
         "spacing: 0.02\ndomain:\n  min: [0, 0]\n  max: [0.4, 0.3]\nregions:\n"
         "  - {type: box, min: [0, 0], max: [0.1, 0.2], phase: water}\n"},
        {"constant/physicalProperties", "gravity: [0, -9.81]\nphases:\n  water: {rho: 1000, mu: 1.0e-3}\n"},
    };
}

class CaseFixture {
public:
    explicit CaseFixture(const std::map<std::string, std::string>& files = damBreakDictionaries()) {
        std::random_device rd;
        dir_ = std::filesystem::temp_directory_path() / ("mmpsTest" + std::to_string(rd()));
        for (const auto& [name, text] : files) write(name, text);
    }
    ~CaseFixture() {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    void write(const std::string& name, const std::string& text) const {
        const auto path = dir_ / name;
        std::filesystem::create_directories(path.parent_path());
        std::ofstream(path) << text;
    }
    void remove(const std::string& name) const { std::filesystem::remove(dir_ / name); }
    std::string dir() const { return dir_.string(); }

private:
    std::filesystem::path dir_;
};

} // namespace mmps::test
