// mmpsDictionary: prints or sets one entry of a case dictionary, like OpenFOAM's foamDictionary.
//   mmpsDictionary -case DIR system/generateDict -entry spacing            prints 0.01
//   mmpsDictionary -case DIR system/generateDict -entry spacing -set 0.005
//   mmpsDictionary -case DIR system/generateDict -entry domain/max -set '[1, 2]'
//   mmpsDictionary -case DIR system/mpsSchemes -entry viscosity/scheme -set implicit   adds it if it is missing
//   mmpsDictionary -case DIR system/generateDict -entry regions/1 -set '{type: circle, centre: [0.5, 0.5], radius: 0.25, phase: gas}'
//   mmpsDictionary -case DIR system/generateDict -entry regions -add '{type: circle, centre: [0.5, 1], radius: 0.1, phase: gas}'
//   mmpsDictionary -case DIR system/controlDict -entry functions/bubbles -remove
// Entries are separated by '/' or '.', list items by their index (regions/1/radius).
// -set edits the value's text in place, so the file's comments and layout are kept; a block (a map or list written
// as indented lines) is replaced by the value written in flow style. As foamDictionary's -set, it adds an entry that
// is missing: as the first key of its block (a new line with the block's indentation), inside a {flow} map before
// its '}', or with the blocks it needs at the end of the file. -add appends an item to a list, -remove takes out a
// key with its value, or a list item.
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

// Column of the character at pos (its distance from the line's start).
std::size_t columnOf(const std::string& text, std::size_t pos) {
    const std::size_t nl = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
    return nl == std::string::npos ? pos : pos - nl - 1;
}

// End (exclusive, before its newline) of the block that starts on the line of pos and is owned by a key or a list
// dash at column `owner`: the lines after it that are indented deeper than the owner (blank and comment lines in
// between included, trailing ones not), and, where `dashesAtOwner`, the items of a list written at the owner's
// column (`key:` followed by `- item` lines without indentation).
std::size_t blockEnd(const std::string& text, std::size_t pos, std::size_t owner, bool dashesAtOwner) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) return text.size();
    std::size_t line = end + 1;
    while (line < text.size()) {
        std::size_t next = text.find('\n', line);
        if (next == std::string::npos) next = text.size();
        std::size_t first = line;
        while (first < next && (text[first] == ' ' || text[first] == '\t')) ++first;
        const bool blank = first == next || text[first] == '#' || text[first] == '\r';
        if (!blank) {
            const std::size_t indent = first - line;
            const bool inside = indent > owner || (dashesAtOwner && indent == owner && text[first] == '-');
            if (!inside) break;
            end = next;
        }
        line = next + 1;
    }
    return end;
}

// The key node of `parent` (a map) named `name`.
YAML::Node mapKey(const YAML::Node& parent, const std::string& name) {
    for (const auto& kv : parent)
        if (kv.first.as<std::string>() == name) return kv.first;
    return YAML::Node();
}

// Start of the line that holds pos.
std::size_t lineStart(const std::string& text, std::size_t pos) {
    const std::size_t nl = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
    return nl == std::string::npos ? 0 : nl + 1;
}

} // namespace

int main(int argc, char** argv) {
    return runApplication("mmpsDictionary", [&] {
        Arguments args(argc, argv, {"-case", "-entry", "-set", "-add"}, {"-keys", "-remove"},
                       "[-case DIR] FILE -entry ENTRY [-set VALUE | -add VALUE | -remove] | FILE -keys");
        if (args.positional().size() != 1)
            throw InputError("give one dictionary file relative to the case, e.g. system/controlDict");
        const std::string caseDir = args.caseDir();
        const std::string file = args.positional()[0];
        const DictEntry root = readDictionary(caseDir, file);
        if (args.has("-keys") || !args.has("-entry")) {
            for (const auto& [k, e] : root.entries()) std::printf("%s\n", k.c_str());
            return 0;
        }
        if (int(args.has("-set")) + int(args.has("-add")) + int(args.has("-remove")) > 1)
            throw InputError("give one of -set, -add and -remove");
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
                if (idx >= cur.size())
                    throw InputError(file, entry, 0, "list index " + parts[k] + " is out of range (the list has " +
                                                         std::to_string(cur.size()) + " items; -add appends one)");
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
        if (!args.has("-set") && !args.has("-add") && !args.has("-remove")) {
            YAML::Emitter out;
            out << chain.back();
            std::printf("%s\n", out.c_str());
            return 0;
        }
        const std::string value = args.has("-remove") ? std::string() : args.get(args.has("-set") ? "-set" : "-add");
        if (!args.has("-remove")) {
            try {
                (void)YAML::Load(value);
            } catch (const YAML::Exception& e) {
                throw InputError(file, entry, 0, "the new value is not valid YAML: " + std::string(e.what()));
            }
            if (value.find('\n') != std::string::npos)
                throw InputError(file, entry, 0, "write the new value on one line, in flow style ({a: 1, b: [2, 3]})");
        }
        const std::string path = (fs::path(caseDir) / file).string();
        std::ifstream in(path);
        std::stringstream buf;
        buf << in.rdbuf();
        std::string text = buf.str();
        const YAML::Node parent = found ? chain[chain.size() - 2] : YAML::Node();
        const YAML::Node target = chain.back();
        const std::size_t pos = found ? std::size_t(target.Mark().pos) : 0;
        const int line = found ? target.Mark().line + 1 : 0;
        // The column owning target's block (its key's, or its list dash's) and, for a map entry, where its key is.
        std::size_t owner = 0, keyPos = std::string::npos;
        if (found) {
            if (parent.IsMap()) {
                keyPos = std::size_t(mapKey(parent, parts.back()).Mark().pos);
                owner = columnOf(text, keyPos);
            } else {
                std::size_t dash = pos;
                while (dash > 0 && (text[dash - 1] == ' ' || text[dash - 1] == '\t')) --dash;
                owner = dash > 0 && text[dash - 1] == '-' ? columnOf(text, dash - 1) : columnOf(text, pos);
            }
        }
        const bool block = found && !target.IsScalar() && text[pos] != '[' && text[pos] != '{';
        // End of target's value text: its block's lines, or the scalar / flow collection.
        const auto targetEnd = [&]() {
            const std::size_t end = block ? blockEnd(text, pos, owner, parent.IsMap() && target.IsSequence()) : valueEnd(text, pos);
            if (end == std::string::npos) throw InputError(file, entry, line, "cannot locate the value in the file");
            return end;
        };
        if (args.has("-add")) {
            if (!target.IsSequence())
                throw InputError(file, entry, line, "-add appends to a list, and this entry is not one; -set replaces a value");
            if (!block) {
                const std::size_t close = targetEnd();
                text = text.substr(0, close - 1) + (target.size() > 0 ? ", " : "") + value + text.substr(close - 1);
            } else {
                // a new item line after the last one, at the first item's dash
                const std::size_t end = targetEnd();
                // (a block list's mark is its first dash)
                const std::size_t dashColumn = text[pos] == '-' ? columnOf(text, pos) : owner + 2;
                text = text.substr(0, end) + "\n" + std::string(dashColumn, ' ') + "- " + value + text.substr(end);
            }
        } else if (args.has("-remove")) {
            const std::size_t start = keyPos != std::string::npos ? keyPos : pos;
            std::size_t end = targetEnd();
            const std::size_t from = lineStart(text, start);
            const std::string before = text.substr(from, start - from);
            const bool ownLine = before.find_first_not_of(" \t-") == std::string::npos;
            const std::size_t after = text.find_first_not_of(" \t\r", end);  // a comment or the line's end?
            if (ownLine && (block || after == std::string::npos || text[after] == '\n' || text[after] == '#')) {
                // the whole lines of the entry (a trailing comment on its last line goes with it)
                end = text.find('\n', end);
                text = text.substr(0, from) + (end == std::string::npos ? std::string() : text.substr(end + 1));
            } else {
                // an item of a flow collection: with the comma after it, or before it for the last one
                std::size_t a = start, b = end;
                std::size_t k = b;
                while (k < text.size() && (text[k] == ' ' || text[k] == '\t')) ++k;
                if (k < text.size() && text[k] == ',') {
                    b = k + 1;
                    while (b < text.size() && text[b] == ' ') ++b;
                } else {
                    std::size_t j = a;
                    while (j > 0 && (text[j - 1] == ' ' || text[j - 1] == '\t')) --j;
                    if (j > 0 && text[j - 1] == ',') a = j - 1;
                }
                text = text.substr(0, a) + text.substr(b);
            }
        } else if (found) {
            if (block && parent.IsMap()) {
                // key:\n  a: 1\n  b: 2  ->  key: VALUE
                const std::size_t colon = text.find(':', keyPos + parts.back().size());
                if (colon == std::string::npos || colon > pos) throw InputError(file, entry, line, "cannot locate the key in the file");
                text = text.substr(0, colon + 1) + " " + value + text.substr(targetEnd());
            } else {
                text = text.substr(0, pos) + value + text.substr(targetEnd());
            }
        } else {
            // parts[missing] is the first key that is not there; chain.back() is the map that should hold it.
            const std::size_t missing = chain.size() - 1;
            const YAML::Node holder = chain.back();
            if (missing > 0 && holder.size() == 0)
                throw InputError(file, entry, holder.Mark().line + 1,
                                 "'" + parts[missing - 1] + "' is empty; write its entries in the file");
            const std::size_t holderPos = missing == 0 ? 0 : std::size_t(holder.Mark().pos);
            if (missing == 0) {  // a top-level key: its blocks at the end of the file
                if (!text.empty() && text.back() != '\n') text += '\n';
                text += nestedBlock(parts, 0, 0, value);
            } else if (text[holderPos] == '{') {
                if (missing + 1 != parts.size())
                    throw InputError(file, entry, holder.Mark().line + 1,
                                     "'" + parts[missing - 1] + "' is a {flow} map; add nested blocks in the file");
                const std::size_t close = valueEnd(text, holderPos);
                if (close == std::string::npos) throw InputError(file, entry, holder.Mark().line + 1, "cannot locate the map in the file");
                text = text.substr(0, close - 1) + ", " + parts[missing] + ": " + value + text.substr(close - 1);
            } else {
                // A block map: new lines after its last entry, indented as its keys. Last, not first: the order of
                // a map can matter (the phases of physicalProperties: a particle's phase is its index there).
                YAML::const_iterator last = holder.begin();
                for (auto it = holder.begin(); it != holder.end(); ++it) last = it;
                const std::size_t lastKey = std::size_t(last->first.Mark().pos);
                const std::size_t column = columnOf(text, lastKey);
                const std::size_t end = blockEnd(text, lastKey, column, last->second.IsSequence());
                std::string lines = nestedBlock(parts, missing, column, value);
                lines.pop_back();  // its newline: the one at `end` closes it
                text = text.substr(0, end) + "\n" + lines + text.substr(end);
            }
        }
        YAML::Node edited;
        try {
            edited = YAML::Load(text);
        } catch (const YAML::Exception& e) {
            throw InputError(file, entry, 0, "this edit would break the file's syntax: " + std::string(e.what()));
        }
        // What -set wrote must read back as the value (a check of the text surgery above).
        if (args.has("-set")) {
            YAML::Node back = edited;
            for (const std::string& part : parts) back = back.IsSequence() ? back[std::stoul(part)] : back[part];
            YAML::Emitter a, b;
            a << back;
            b << YAML::Load(value);
            if (std::string(a.c_str()) != b.c_str())
                throw InputError(file, entry, 0, "the edit would not read back as the value (it reads '" + std::string(a.c_str()) +
                                                     "'); edit the file by hand");
        }
        const std::string tmp = path + ".tmp";
        {
            std::ofstream out(tmp);
            out << text;
            if (!out) throw InputError(file, "", 0, "cannot write the file");
        }
        fs::rename(tmp, path);
        // A new key may be a misspelt one: the solver rejects unknown keys, but only when it reads the file.
        if (args.has("-set") && !found)
            std::fprintf(stderr, "mmpsDictionary: note: %s had no entry '%s'; added it (mmpsSolver -checkDictionaries "
                                 "checks its name)\n", file.c_str(), entry.c_str());
        return 0;
    });
}
