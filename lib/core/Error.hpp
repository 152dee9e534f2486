// Errors that end an application with a one-line message and exit code 1.
#pragma once
#include <stdexcept>
#include <string>

namespace mmps {

// Bad user input: names the file, the key (and line when known) and what was expected.
class InputError : public std::runtime_error {
public:
    InputError(const std::string& file, const std::string& key, int line, const std::string& what)
        : std::runtime_error(format(file, key, line, what)) {}
    explicit InputError(const std::string& message) : std::runtime_error(message) {}

private:
    static std::string format(const std::string& file, const std::string& key, int line,
                              const std::string& what) {
        std::string s = file;
        if (!key.empty()) s += ": key '" + key + "'";
        if (line > 0) s += " (line " + std::to_string(line) + ")";
        return s + ": " + what;
    }
};

// A run that cannot go on (NaN, particles leaving the domain, ...).
class SolverError : public std::runtime_error {
public:
    explicit SolverError(const std::string& message) : std::runtime_error(message) {}
};

} // namespace mmps
