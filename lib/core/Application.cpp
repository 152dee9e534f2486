#include "core/Application.hpp"

#include "core/Error.hpp"
#include "core/Version.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace mmps {

namespace {
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
} // namespace

Arguments::Arguments(int argc, char** argv, const std::vector<std::string>& options,
                     const std::vector<std::string>& switches, const std::string& usage) {
    for (int a = 1; a < argc; ++a) {
        const std::string s = argv[a];
        if (s == "-help" || s == "--help" || s == "-h") {
            std::printf("Usage: %s %s\n", argv[0], usage.c_str());
            std::exit(0);
        }
        if (std::find(options.begin(), options.end(), s) != options.end()) {
            if (a + 1 >= argc) throw UsageError("option " + s + " needs a value; usage: " + usage);
            values_[s] = argv[++a];
        } else if (std::find(switches.begin(), switches.end(), s) != switches.end()) {
            values_[s] = "";
        } else if (!s.empty() && s[0] == '-') {
            throw UsageError("unknown option '" + s + "'; usage: " + usage);
        } else {
            positional_.push_back(s);
        }
    }
}

std::string Arguments::get(const std::string& flag, const std::string& def) const {
    const auto it = values_.find(flag);
    return it == values_.end() ? def : it->second;
}

void printHeader(const std::string& app, const std::string& caseDir) {
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    std::printf("%s  (mmps %s, git %s)\n  case     %s\n  threads  %d\n", app.c_str(), version, gitRevision,
                std::filesystem::absolute(caseDir).lexically_normal().string().c_str(), threads);
    std::fflush(stdout);
}

int runApplication(const std::string& app, const std::function<int()>& body) {
    try {
        return body();
    } catch (const InputError& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "%s: error: %s\n", app.c_str(), e.what());
    } catch (const SolverError& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "%s: error: %s\n", app.c_str(), e.what());
    } catch (const UsageError& e) {
        std::fprintf(stderr, "%s: error: %s\n", app.c_str(), e.what());
    } catch (const std::exception& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "%s: error: %s\n", app.c_str(), e.what());
    }
    return 1;
}

} // namespace mmps
