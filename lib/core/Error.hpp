// Errors that end an application with a one-line message and exit code 1.
#pragma once
#include <stdexcept>
#include <string>

namespace mmps {

// Bad user input: names the file, the key (and line when known) and what was expected.
class InputError : public std::runtime_error {
public:
    InputError(const std::string& file, const std::string& key, int line, const std::string& what)
        : std::runtime_error(printable(format(file, key, line, what))) {}
    explicit InputError(const std::string& message) : std::runtime_error(printable(message)) {}

    // The message stays one line whatever bytes a bad file holds: control characters become \xNN.
    static std::string printable(const std::string& s) {
        std::string out;
        for (const char ch : s) {
            const unsigned char c = static_cast<unsigned char>(ch);
            if (c < 0x20 || c == 0x7f) {
                static const char hex[] = "0123456789abcdef";
                out += "\\x";
                out += hex[c >> 4];
                out += hex[c & 15];
            } else {
                out += ch;
            }
        }
        return out;
    }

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
