// mmpsDictionary: prints or sets one entry of a case dictionary, like OpenFOAM's foamDictionary.
//   mmpsDictionary -case DIR system/generateDict -entry spacing            prints 0.01
//   mmpsDictionary -case DIR system/generateDict -entry spacing -set 0.005
//   mmpsDictionary -case DIR system/generateDict -entry domain/max -set '[1, 2]'
//   mmpsDictionary -case DIR system/mpsSchemes -entry viscosity/scheme -set implicit   adds it if it is missing
// Entries are separated by '/' or '.', list items by their index (regions/1/radius).
// -set edits the value's text in place, so the file's comments and layout are kept. As foamDictionary's -set, it
// adds an entry that is missing: as the first key of its block (a new line with the block's indentation), inside a
// {flow} map before its '}', or with the blocks it needs at the end of the file.
#include "caseIO/Dictionary.hpp"
#include "core/Application.hpp"
#include "core/Error.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace mmps;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> splitEntry(const std::string& entry) {
    std::vector<std::string> parts;
    std::string cur;
    for (char ch : entry) {
        if (ch == '/' || ch == '.') {
            if (!cur.empty()) parts.push_back(cur);
            cur.clear();
        } else {
            cur += ch;
        }
    }
    if (!cur.empty()) parts.push_back(cur);
    return parts;
}

// End (exclusive) of the value text that starts at pos: a quoted or plain scalar, or a flow list/map.
std::size_t valueEnd(const std::string& text, std::size_t pos) {
    const char c = text[pos];
    if (c == '[' || c == '{') {
        int depth = 0;
        for (std::size_t k = pos; k < text.size(); ++k) {
            if (text[k] == '[' || text[k] == '{') ++depth;
            if (text[k] == ']' || text[k] == '}') {
                if (--depth == 0) return k + 1;
            }
        }
        return std::string::npos;
    }
    if (c == '"' || c == '\'') {
        const std::size_t k = text.find(c, pos + 1);
        return k == std::string::npos ? k : k + 1;
    }
    std::size_t k = pos;
    while (k < text.size() && text[k] != '\n' && text[k] != ',' && text[k] != ']' && text[k] != '}' &&
           !(text[k] == '#' && k > pos && text[k - 1] == ' '))
        ++k;
    while (k > pos && (text[k - 1] == ' ' || text[k - 1] == '\t' || text[k - 1] == '\r')) --k;
    return k;
}

// The block lines of parts[from..] (each key one level in from the previous), the last carrying the value.
std::string nestedBlock(const std::vector<std::string>& parts, std::size_t from, std::size_t indent,
                        const std::string& value) {
    std::string lines;
    for (std::size_t m = from; m < parts.size(); ++m) {
        lines += std::string(indent + 2 * (m - from), ' ') + parts[m] + ":";
        lines += m + 1 == parts.size() ? " " + value + "\n" : "\n";
    }
    return lines;
}

} // namespace

int main(int argc, char** argv) {
    return runApplication("mmpsDictionary", [&] {
        Arguments args(argc, argv, {"-case", "-entry", "-set"}, {"-keys"},
                       "[-case DIR] FILE -entry ENTRY [-set VALUE] | FILE -keys");
        if (args.positional().size() != 1)
            throw InputError("give one dictionary file relative to the case, e.g. system/controlDict");
        const std::string caseDir = args.caseDir();
        const std::string file = args.positional()[0];
        const DictEntry root = readDictionary(caseDir, file);
        if (args.has("-keys") || !args.has("-entry")) {
            for (const auto& [k, e] : root.entries()) std::printf("%s\n", k.c_str());
            return 0;
        }
        const std::string entry = args.get("-entry");
        const std::vector<std::string> parts = splitEntry(entry);
        if (parts.empty()) throw InputError(file, entry, 0, "empty entry name");
        YAML::Node node = root.node();
        std::vector<YAML::Node> chain{node};
        for (std::size_t k = 0; k < parts.size(); ++k) {
            YAML::Node cur = chain.back();
            YAML::Node next;
            if (cur.IsSequence()) {
                std::size_t idx = 0;
                try {
                    idx = std::stoul(parts[k]);
                } catch (...) {
                    throw InputError(file, entry, 0, "'" + parts[k] + "' is not a list index");
                }
                if (idx >= cur.size()) throw InputError(file, entry, 0, "list index " + parts[k] + " is out of range");
                next = cur[idx];
            } else if (cur.IsMap() && cur[parts[k]].IsDefined()) {
                next = cur[parts[k]];
            } else {
                // -set adds a missing key of a map (and the maps below it); a missing list item is an error.
                if (!args.has("-set") || !cur.IsMap()) throw InputError(file, entry, 0, "no such entry");
                break;
            }
            chain.push_back(next);
        }
        const bool found = chain.size() == parts.size() + 1;
        if (!args.has("-set")) {
            YAML::Emitter out;
            out << chain.back();
            std::printf("%s\n", out.c_str());
            return 0;
        }
        const std::string value = args.get("-set");
        try {
            (void)YAML::Load(value);
        } catch (const YAML::Exception& e) {
            throw InputError(file, entry, 0, "the new value is not valid YAML: " + std::string(e.what()));
        }
        const std::string path = (fs::path(caseDir) / file).string();
        std::ifstream in(path);
        std::stringstream buf;
        buf << in.rdbuf();
        std::string text = buf.str();
        if (found) {
            const YAML::Node target = chain.back();
            const std::size_t pos = std::size_t(target.Mark().pos);
            const std::size_t end = pos < text.size() ? valueEnd(text, pos) : std::string::npos;
            if (!target.IsScalar() && !(target.IsSequence() && text[pos] == '[')) {
                // name the entries it holds, which can be set one by one
                std::string inner;
                if (target.IsMap()) {
                    int shown = 0;
                    for (const auto& kv : target) {
                        if (shown++ == 3) { inner += ", ..."; break; }
                        inner += (shown > 1 ? ", " : "") + entry + "/" + kv.first.as<std::string>();
                    }
                } else if (target.IsSequence() && target.size() > 0) {
                    inner = entry + "/0 ... " + entry + "/" + std::to_string(target.size() - 1);
                }
                throw InputError(file, entry, target.Mark().line + 1,
                                 "only single values and [a, b] lists can be set; set the entries inside one by one" +
                                     (inner.empty() ? std::string() : " (" + inner + ")") + ", or edit the block in the file");
            }
            if (end == std::string::npos) throw InputError(file, entry, target.Mark().line + 1, "cannot locate the value in the file");
            text = text.substr(0, pos) + value + text.substr(end);
        } else {
            // parts[missing] is the first key that is not there; chain.back() is the map that should hold it.
            const std::size_t missing = chain.size() - 1;
            const YAML::Node parent = chain.back();
            if (missing > 0 && parent.size() == 0)
                throw InputError(file, entry, parent.Mark().line + 1,
                                 "'" + parts[missing - 1] + "' is empty; write its entries in the file");
            const std::size_t parentPos = missing == 0 ? 0 : std::size_t(parent.Mark().pos);
            if (missing == 0) {  // a top-level key: its blocks at the end of the file
                if (!text.empty() && text.back() != '\n') text += '\n';
                text += nestedBlock(parts, 0, 0, value);
            } else if (text[parentPos] == '{') {
                if (missing + 1 != parts.size())
                    throw InputError(file, entry, parent.Mark().line + 1,
                                     "'" + parts[missing - 1] + "' is a {flow} map; add nested blocks in the file");
                const std::size_t close = valueEnd(text, parentPos);
                if (close == std::string::npos) throw InputError(file, entry, parent.Mark().line + 1, "cannot locate the map in the file");
                text = text.substr(0, close - 1) + ", " + parts[missing] + ": " + value + text.substr(close - 1);
            } else {
                // A block map: a new first line, indented as its first key.
                const std::size_t keyPos = std::size_t(parent.begin()->first.Mark().pos);
                const std::size_t newline = text.rfind('\n', keyPos);
                const std::size_t lineStart = newline == std::string::npos ? 0 : newline + 1;
                text = text.substr(0, lineStart) + nestedBlock(parts, missing, keyPos - lineStart, value) +
                       text.substr(lineStart);
            }
        }
        try {
            (void)YAML::Load(text);
        } catch (const YAML::Exception& e) {
            throw InputError(file, entry, 0, "setting this value would break the file's syntax: " + std::string(e.what()));
        }
        const std::string tmp = path + ".tmp";
        {
            std::ofstream out(tmp);
            out << text;
            if (!out) throw InputError(file, "", 0, "cannot write the file");
        }
        fs::rename(tmp, path);
        return 0;
    });
}
