// mmpsDictionary: prints or sets one entry of a case dictionary, like OpenFOAM's foamDictionary.
//   mmpsDictionary -case DIR system/generateDict -entry spacing            prints 0.01
//   mmpsDictionary -case DIR system/generateDict -entry spacing -set 0.005
//   mmpsDictionary -case DIR system/generateDict -entry domain/max -set '[1, 2]'
// Entries are separated by '/' or '.', list items by their index (regions/1/radius).
// -set edits the value's text in place, so the file's comments and layout are kept.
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
                const bool appendable = args.has("-set") && k + 1 == parts.size() && k == 0;
                if (!appendable) throw InputError(file, entry, 0, "no such entry");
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
            if (!target.IsScalar() && !(target.IsSequence() && text[pos] == '['))
                throw InputError(file, entry, target.Mark().line + 1,
                                 "only single values and [a, b] lists can be set; edit nested blocks in the file");
            if (end == std::string::npos) throw InputError(file, entry, target.Mark().line + 1, "cannot locate the value in the file");
            text = text.substr(0, pos) + value + text.substr(end);
        } else {
            if (!text.empty() && text.back() != '\n') text += '\n';
            text += parts[0] + ": " + value + "\n";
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
