// A YAML dictionary of a case (OpenFOAM file names, YAML syntax), read with yaml-cpp.
// Every access goes through DictEntry, which knows its file and key path, so that every bad input
// ends in one InputError line naming the file, the key, the line and what was expected.
#pragma once
#include <yaml-cpp/yaml.h>

#include <array>
#include <set>
#include <string>
#include <vector>

namespace mmps {

class DictEntry {
public:
    DictEntry(YAML::Node node, std::string file, std::string path)
        : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }
    int line() const;  // 1-based, 0 when unknown
    const YAML::Node& node() const { return node_; }

    bool has(const std::string& key) const;
    bool isMap() const { return node_.IsMap(); }
    bool isSequence() const { return node_.IsSequence(); }

    // Required sub-entry.
    DictEntry at(const std::string& key) const;
    // Optional sub-dictionary: the entry, or an empty one (all its keys take their defaults).
    DictEntry optionalMap(const std::string& key) const;
    // i-th element of a sequence.
    DictEntry operator[](std::size_t i) const;
    std::size_t size() const { return node_.size(); }
    // Map entries in document order.
    std::vector<std::pair<std::string, DictEntry>> entries() const;

    // Conversions with type errors naming this entry.
    double asDouble() const;
    int asInt() const;
    bool asBool() const;
    std::string asString() const;
    std::vector<double> asVector() const;
    // A string that must be one of `choices`.
    std::string asChoice(const std::vector<std::string>& choices) const;

    // Value of a key, or its default (logged) when the key is absent.
    double get(const std::string& key, double def) const;
    int get(const std::string& key, int def) const;
    bool get(const std::string& key, bool def) const;
    std::string getChoice(const std::string& key, const std::string& def,
                          const std::vector<std::string>& choices) const;

    // Every key of this map must be one of `allowed`; otherwise the error suggests the nearest.
    void allowKeys(const std::vector<std::string>& allowed) const;
    void requireMap() const;

    // Range checks: throw naming this entry.
    [[noreturn]] void fail(const std::string& expected) const;

private:
    std::string keyName(const YAML::Node& key) const;
    std::string child(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    YAML::Node node_;
    std::string file_;
    std::string path_;
};

// Loads `caseDir/relPath`; a missing file or a YAML syntax error is an InputError.
DictEntry readDictionary(const std::string& caseDir, const std::string& relPath);

// A number as the messages show it (6 significant digits, as std::ostream does).
std::string formatNumber(double x);

// Edit distance, for "did you mean" hints.
int editDistance(const std::string& a, const std::string& b);
// "; did you mean 'x'?" for the candidate nearest `name` where it is near enough to be a misspelling, else "".
std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates);

} // namespace mmps
