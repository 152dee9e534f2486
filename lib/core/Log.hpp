// Minimal logger: everything goes to stdout (the template Allrun scripts tee it into log.<app>).
#pragma once
#include <cstdio>
#include <string>

namespace mmps::log {

inline void info(const std::string& s) { std::printf("%s\n", s.c_str()); std::fflush(stdout); }
inline void warning(const std::string& s) { std::printf("--> warning: %s\n", s.c_str()); std::fflush(stdout); }
// Defaults are logged so that a run can be reproduced from its log alone.
inline void usingDefault(const std::string& file, const std::string& key, const std::string& value) {
    std::printf("    default %s: %s = %s\n", file.c_str(), key.c_str(), value.c_str());
    std::fflush(stdout);
}

} // namespace mmps::log
