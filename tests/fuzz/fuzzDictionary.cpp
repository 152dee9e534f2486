// libFuzzer target: the dictionary readers on arbitrary bytes. The first byte picks the dictionary; the rest
// replaces it in a valid two-phase case. Any outcome but success or an InputError (one message naming the file)
// is a finding: another exception type, a crash, a hang or a sanitizer report.
#include "caseIO/CaseSettings.hpp"
#include "core/Error.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
const char* const files[] = {"system/controlDict", "system/generateDict", "system/mpsSchemes", "system/mpsSolution",
                             "constant/physicalProperties"};
const char* const valid[] = {
    "endTime: 1\ndeltaT: 1e-3\nwriteInterval: 0.1\nfunctions:\n  b: {type: bubbles, interval: 0.01, phase: gas}\n",
    "spacing: 0.05\ndomain: {min: [0, 0], max: [1, 2]}\nboundary: {xMin: freeSlip, xMax: freeSlip, yMin: noSlip, yMax: noSlip}\n"
    "regions:\n  - {type: box, min: [0, 0], max: [1, 2], phase: liquid}\n  - {type: circle, centre: [0.5, 0.5], radius: 0.25, phase: gas}\n",
    "reGradient: 3.1\nreLaplacian: 3.1\ngamma: 0.01\ncompressibility: {soundSpeed: {gas: 30}}\nsurfaceTension: {smoothingRadius: 3.1}\n",
    "pressure: {solver: CG, preconditioner: incompleteCholesky, tolerance: 1e-8, maxIter: 2000}\n",
    "gravity: [0, -0.98]\nphases:\n  liquid: {rho: 1000, mu: 10}\n  gas: {rho: 1, mu: 0.1, compressible: true}\n"
    "surfaceTension:\n  - {between: [liquid, gas], sigma: 24.5}\n"};

std::string caseDir() {
    static std::string dir;
    if (dir.empty()) {
        dir = (fs::temp_directory_path() / ("mmpsFuzzDictionary." + std::to_string(getpid()))).string();
        fs::create_directories(fs::path(dir) / "system");
        fs::create_directories(fs::path(dir) / "constant");
    }
    return dir;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    std::freopen("/dev/null", "w", stdout);  // the readers log their defaults
    const std::string dir = caseDir();
    const int which = data[0] % 5;
    for (int k = 0; k < 5; ++k) {
        std::ofstream out(fs::path(dir) / files[k], std::ios::binary | std::ios::trunc);
        if (k == which) out.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
        else out << valid[k];
    }
    try {
        mmps::readCase(dir);
    } catch (const mmps::InputError& e) {
        const std::string m = e.what();
        if (m.find('\n') != std::string::npos) {
            std::fprintf(stderr, "finding: a multi-line error message: %s\n", m.c_str());
            std::abort();
        }
    }
    return 0;
}
