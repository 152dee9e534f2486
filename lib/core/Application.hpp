// What every mmps app shares: "-case DIR" and other options, the header, and one-line errors.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mmps {

class Arguments {
public:
    // `options` lists the flags that take a value (e.g. "-case"); `switches` those that do not.
    Arguments(int argc, char** argv, const std::vector<std::string>& options, const std::vector<std::string>& switches,
              const std::string& usage);
    std::string get(const std::string& flag, const std::string& def = "") const;
    bool has(const std::string& flag) const { return values_.count(flag) > 0; }
    const std::vector<std::string>& positional() const { return positional_; }
    std::string caseDir() const { return get("-case", "."); }
    // The value of a numeric option (def when absent); not a number, or not > 0 when `positive`, is an error.
    double number(const std::string& flag, double def, bool positive = true) const;
    // A list of numbers "a,b,c" (or "a b c"); empty when absent.
    std::vector<double> numbers(const std::string& flag) const;

private:
    std::map<std::string, std::string> values_;
    std::vector<std::string> positional_;
};

// Prints the header (app, version, git revision, case, threads).
// showThreads false: the app sets its own thread count later and reports it (mmpsSolver: controlDict threads).
void printHeader(const std::string& app, const std::string& caseDir, bool showThreads = true);

// Runs body; InputError and SolverError end with "app: error: <message>" and exit code 1.
int runApplication(const std::string& app, const std::function<int()>& body);

} // namespace mmps
