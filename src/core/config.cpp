#include "texsim/config.hpp"

#include <algorithm>
#include <charconv>
#include <iomanip>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/strict_json.hpp"
#include "texsim/error.hpp"

namespace texsim {

std::string KnobInfo::name() const {
    return std::string(group) + "." + std::string(key);
}

std::vector<std::string> KnobInfo::choice_names() const {
    std::vector<std::string> out;
    if (choices.empty()) return out;
    std::string_view rest = choices;
    while (true) {
        const auto bar = rest.find('|');
        out.emplace_back(rest.substr(0, bar));
        if (bar == std::string_view::npos) break;
        rest.remove_prefix(bar + 1);
    }
    return out;
}

std::string KnobInfo::value_name(std::int64_t v) const {
    const auto names = choice_names();
    if (!names.empty() && v >= 0 && v < std::int64_t(names.size())) return names[v];
    return std::to_string(v);
}

const std::vector<KnobInfo>& knobs() {
    static const std::vector<KnobInfo> table = {
#define TEXSIM_KNOB_INFO(member, group, key, def, lo, hi, unit, choices, doc)                      \
    KnobInfo{&HardwareConfig::member, group, key, def, lo, hi, unit, choices, doc},
        TEXSIM_KNOBS(TEXSIM_KNOB_INFO)
#undef TEXSIM_KNOB_INFO
    };
    return table;
}

const KnobInfo* find_knob(std::string_view name) {
    for (const auto& k : knobs())
        if (k.name() == name) return &k;
    return nullptr;
}

std::int64_t parse_knob_value(const KnobInfo& k, std::string_view text, const std::string& where) {
    const auto names = k.choice_names();
    if (!names.empty()) {
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == text) return std::int64_t(i);
        throw InputError(where, "knob " + k.name() + ": expected one of " + std::string(k.choices) +
                                    ", got '" + std::string(text) + "'");
    }
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size())
        throw InputError(where, "knob " + k.name() + ": expected an integer, got '" +
                                    std::string(text) + "'");
    if (v < k.min || v > k.max)
        throw InputError(where, "knob " + k.name() + ": " + std::string(text) +
                                    " is out of range [" + std::to_string(k.min) + ", " +
                                    std::to_string(k.max) + "]");
    return v;
}

std::uint64_t config_hash(const HardwareConfig& c) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const auto& k : knobs()) {
        const std::string line = k.name() + "=" + std::to_string(c.*k.member) + "\n";
        for (unsigned char ch : line) {
            h ^= ch;
            h *= 0x100000001b3ull;
        }
    }
    return h;
}

std::string hash_hex(std::uint64_t h) {
    static const char* digits = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 15; i >= 0; --i, h >>= 4) s[i] = digits[h & 15];
    return s;
}

nlohmann::json to_json(const HardwareConfig& c) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& k : knobs()) {
        const std::string group(k.group), key(k.key);
        if (k.choices.empty())
            j[group][key] = c.*k.member;
        else
            j[group][key] = k.value_name(c.*k.member);
    }
    return j;
}

void check_config_consistency(const HardwareConfig& c, const std::string& where) {
    // The texel cache needs one complete set: at least as many lines as ways.
    const std::int64_t lines = c.cache_size_kib * 1024 / c.cache_line_bytes;
    if (lines < c.cache_ways)
        throw InputError(where, std::to_string(c.cache_size_kib) + " KiB (cache.size_kib) of " +
                                    std::to_string(c.cache_line_bytes) +
                                    "-byte lines (cache.line_bytes) is " + std::to_string(lines) +
                                    " line(s), fewer than the " + std::to_string(c.cache_ways) +
                                    " ways (cache.ways): a set needs a line for each way");
}

HardwareConfig config_from_json(const nlohmann::json& j, const std::string& file,
                                const std::string& path_prefix) {
    HardwareConfig c;
    std::vector<std::string> groups;
    for (const auto& k : knobs())
        if (std::find(groups.begin(), groups.end(), k.group) == groups.end())
            groups.emplace_back(k.group);
    const JsonNode root(j, file, path_prefix);
    if (j.is_object()) {
        for (const auto& item : j.items()) {
            if (std::find(groups.begin(), groups.end(), item.key()) != groups.end()) continue;
            const std::string near = nearest_key(item.key(), groups);
            throw InputError(root.child(item.key()).where(),
                             "unknown configuration group" +
                                 (near.empty() ? "" : " (did you mean '" + near + "'?)"));
        }
    }
    JsonObject top(root, groups);
    for (const std::string& group : top.keys()) {
        std::vector<std::string> keys;
        for (const auto& k : knobs())
            if (k.group == group) keys.emplace_back(k.key);
        JsonObject g(top.at(group), std::move(keys));
        for (const auto& k : knobs()) {
            if (k.group != group) continue;
            const auto v = g.get(std::string(k.key));
            if (!v) continue;
            if (k.choices.empty()) {
                c.*k.member = v->integer(k.min, k.max);
            } else {
                const auto names = k.choice_names();
                const std::string s = v->string();
                bool found = false;
                for (std::size_t i = 0; i < names.size(); ++i) {
                    if (names[i] == s) {
                        c.*k.member = std::int64_t(i);
                        found = true;
                    }
                }
                if (!found) v->fail("expected one of " + std::string(k.choices));
            }
        }
        g.finish();
    }
    top.finish();
    check_config_consistency(
        c, file + ": " + (path_prefix.empty() ? "cache.ways" : path_prefix + ".cache.ways"));
    return c;
}

HardwareConfig load_config_file(const std::string& path) {
    const nlohmann::json j = read_json_file(path);
    return config_from_json(j, path, "");
}

void print_knob_table(std::ostream& out) {
    out << std::left << std::setw(28) << "knob" << std::setw(10) << "default" << std::setw(14)
        << "range" << std::setw(12) << "unit"
        << "description\n";
    for (const auto& k : knobs()) {
        const std::string range = k.choices.empty()
                                      ? std::to_string(k.min) + ".." + std::to_string(k.max)
                                      : std::string(k.choices);
        out << std::left << std::setw(28) << k.name() << std::setw(10) << k.value_name(k.def)
            << std::setw(14) << range << std::setw(12) << k.unit << k.doc << "\n";
    }
}

void print_knob_markdown(std::ostream& out) {
    out << "| knob | default | range | unit | description |\n|---|---|---|---|---|\n";
    for (const auto& k : knobs()) {
        const std::string range = k.choices.empty()
                                      ? std::to_string(k.min) + " … " + std::to_string(k.max)
                                      : std::string(k.choices);
        out << "| `" << k.name() << "` | " << k.value_name(k.def) << " | " << range << " | "
            << k.unit << " | " << k.doc << " |\n";
    }
}

} // namespace texsim
