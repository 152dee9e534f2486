#include "core/Application.hpp"

#include "core/Error.hpp"
#include "core/Version.hpp"

#include <algorithm>
#include <cmath>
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

double Arguments::number(const std::string& flag, double def, bool positive) const {
    if (!has(flag)) return def;
    const std::string text = get(flag);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v) || (positive && !(v > 0)))
        throw InputError("option " + flag + ": '" + text + "' is not a" + (positive ? " positive" : "") + " number");
    return v;
}

std::vector<double> Arguments::numbers(const std::string& flag) const {
    std::vector<double> out;
    if (!has(flag)) return out;
    std::string text = get(flag);
    for (char& c : text)
        if (c == ',' || c == ';') c = ' ';
    const char* p = text.c_str();
    while (*p) {
        while (*p == ' ') ++p;
        if (!*p) break;
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p || !std::isfinite(v)) throw InputError("option " + flag + ": '" + get(flag) + "' is not a list of numbers");
        out.push_back(v);
        p = end;
    }
    return out;
}

void printHeader(const std::string& app, const std::string& caseDir, bool showThreads) {
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    std::printf("%s  (mmps %s, git %s)\n  case     %s\n", app.c_str(), version, gitRevision,
                std::filesystem::absolute(caseDir).lexically_normal().string().c_str());
    if (showThreads) std::printf("  threads  %d\n", threads);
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
