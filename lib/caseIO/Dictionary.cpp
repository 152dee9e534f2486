#include "caseIO/Dictionary.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

namespace mmps {

std::string formatNumber(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

namespace {
std::string shown(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing";
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    return "a dictionary";
}
// YAML keeps both entries of a key written twice in one map and lookups return the first, so the second (often
// the user's edit at the end of a file) would be ignored without a word: an input error instead.
void rejectDuplicateKeys(const YAML::Node& n, const std::string& file, const std::string& path) {
    if (n.IsMap()) {
        std::vector<std::pair<std::string, int>> seen;  // key, line (1-based)
        for (auto it = n.begin(); it != n.end(); ++it) {
            const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
            const int line = it->first.Mark().line + 1;
            const std::string keyPath = path.empty() ? key : path + "." + key;
            for (const auto& [other, otherLine] : seen)
                if (other == key && !key.empty())
                    throw InputError(file, keyPath, line,
                                     "the key is written twice in the same dictionary (also at line " +
                                         std::to_string(otherLine) + "); keep one of them");
            seen.emplace_back(key, line);
            rejectDuplicateKeys(it->second, file, keyPath);
        }
    } else if (n.IsSequence()) {
        for (std::size_t i = 0; i < n.size(); ++i)
            rejectDuplicateKeys(n[i], file, path + "[" + std::to_string(i) + "]");
    }
}
} // namespace

int editDistance(const std::string& a, const std::string& b) {
    std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = int(i);
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

int DictEntry::line() const {
    if (!node_.IsDefined()) return 0;
    const int l = node_.Mark().line;
    return l >= 0 ? l + 1 : 0;
}

void DictEntry::fail(const std::string& expected) const {
    throw InputError(file_, path_, line(), expected);
}

void DictEntry::requireMap() const {
    if (!node_.IsMap()) fail("expected a dictionary (key: value lines), got " + shown(node_));
}

bool DictEntry::has(const std::string& key) const {
    return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

DictEntry DictEntry::at(const std::string& key) const {
    requireMap();
    if (!has(key)) throw InputError(file_, child(key), line(), "required key is missing");
    return DictEntry(node_[key], file_, child(key));
}

DictEntry DictEntry::optionalMap(const std::string& key) const {
    if (has(key)) return at(key);
    return DictEntry(YAML::Node(YAML::NodeType::Map), file_, child(key));
}

DictEntry DictEntry::operator[](std::size_t i) const {
    return DictEntry(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

// A key must be a plain name: YAML also allows a list or a map as key ("? [a, b]: 1"), which no dictionary uses
// (found by tests/fuzz/fuzzDictionary).
std::string DictEntry::keyName(const YAML::Node& key) const {
    if (!key.IsScalar())
        throw InputError(file_, path_, key.Mark().line >= 0 ? key.Mark().line + 1 : 0,
                         "a key must be a plain name, not a list or a dictionary");
    return key.Scalar();
}

std::vector<std::pair<std::string, DictEntry>> DictEntry::entries() const {
    requireMap();
    std::vector<std::pair<std::string, DictEntry>> out;
    for (const auto& kv : node_) {
        const std::string k = keyName(kv.first);
        out.emplace_back(k, DictEntry(kv.second, file_, child(k)));
    }
    return out;
}

double DictEntry::asDouble() const {
    try {
        if (node_.IsScalar()) return node_.as<double>();
    } catch (const YAML::Exception&) {
    }
    fail("expected a number, got " + shown(node_));
}

int DictEntry::asInt() const {
    try {
        if (node_.IsScalar()) return node_.as<int>();
    } catch (const YAML::Exception&) {
    }
    fail("expected an integer, got " + shown(node_));
}

bool DictEntry::asBool() const {
    try {
        if (node_.IsScalar()) return node_.as<bool>();
    } catch (const YAML::Exception&) {
    }
    fail("expected true or false, got " + shown(node_));
}

std::string DictEntry::asString() const {
    if (!node_.IsScalar()) fail("expected a word, got " + shown(node_));
    return node_.Scalar();
}

std::vector<double> DictEntry::asVector() const {
    if (!node_.IsSequence()) fail("expected a list of numbers like [0, 0], got " + shown(node_));
    std::vector<double> v;
    for (std::size_t i = 0; i < node_.size(); ++i) v.push_back((*this)[i].asDouble());
    return v;
}

std::string DictEntry::asChoice(const std::vector<std::string>& choices) const {
    const std::string s = asString();
    if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    fail("expected one of " + list + ", got '" + s + "'");
}

double DictEntry::get(const std::string& key, double def) const {
    if (has(key)) return at(key).asDouble();
    log::usingDefault(file_, child(key), formatNumber(def));
    return def;
}

int DictEntry::get(const std::string& key, int def) const {
    if (has(key)) return at(key).asInt();
    log::usingDefault(file_, child(key), std::to_string(def));
    return def;
}

bool DictEntry::get(const std::string& key, bool def) const {
    if (has(key)) return at(key).asBool();
    log::usingDefault(file_, child(key), def ? "true" : "false");
    return def;
}

std::string DictEntry::getChoice(const std::string& key, const std::string& def,
                                 const std::vector<std::string>& choices) const {
    if (has(key)) return at(key).asChoice(choices);
    log::usingDefault(file_, child(key), def);
    return def;
}

std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    int bestD = 1 << 30;
    for (const auto& a : candidates) {
        const int d = editDistance(name, a);
        if (d < bestD) bestD = d, best = a;
    }
    return !best.empty() && bestD <= std::max<int>(2, int(name.size()) / 3) ? "; did you mean '" + best + "'?" : "";
}

void DictEntry::allowKeys(const std::vector<std::string>& allowed) const {
    requireMap();
    for (const auto& kv : node_) {
        const std::string k = keyName(kv.first);
        if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
        std::string msg = "unknown key" + didYouMean(k, allowed);
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        msg += " (allowed: " + list + ")";
        const int l = kv.first.Mark().line;
        throw InputError(file_, child(k), l >= 0 ? l + 1 : 0, msg);
    }
}

DictEntry readDictionary(const std::string& caseDir, const std::string& relPath) {
    const std::string path = (std::filesystem::path(caseDir) / relPath).string();
    if (!std::filesystem::exists(path))
        throw InputError(relPath, "", 0,
                         "file not found in case '" + caseDir + "'; copy it from a case template (caseTemplates/)");
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::ParserException& e) {
        throw InputError(relPath, "", e.mark.line + 1, "YAML syntax error: " + e.msg);
    } catch (const YAML::Exception& e) {
        throw InputError(relPath, "", 0, std::string("cannot read: ") + e.what());
    }
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);  // an empty file means all defaults
    rejectDuplicateKeys(root, relPath, "");
    DictEntry d(root, relPath, "");
    d.requireMap();
    return d;
}

} // namespace mmps
