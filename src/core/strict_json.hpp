// Strict reading of JSON documents: every value is checked for type, range and finiteness,
// every key of an object must be known and is read once, and each error names the file and the
// JSON path. Limits (docs/scenes.md, "Input limits"): kMaxJsonBytes, 64 levels of nesting.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace texsim {

// A JSON file (scene, hardware configuration) is read whole into memory: at most this many
// bytes (64 MiB), so that /dev/zero or a runaway file cannot exhaust memory.
constexpr std::uint64_t kMaxJsonBytes = std::uint64_t(64) << 20;

// `s` made safe and short for an error message: control bytes (NUL included), DEL, C1 controls
// and bidirectional overrides escaped (\xNN, \uNNNN), bytes that are not UTF-8 escaped as \xNN,
// and everything after `max_chars` characters replaced by "…".
std::string printable(std::string_view s, std::size_t max_chars = 60);
// A file name for a message: escaped like any name, cut only when absurdly long.
inline std::string printable_path(std::string_view s) {
    return printable(s, 1024);
}

// The known key nearest to `key` by edit distance, if it is near enough to be a misspelling;
// "" otherwise.
std::string nearest_key(std::string_view key, const std::vector<std::string>& known);

class JsonNode {
public:
    JsonNode(const nlohmann::json& j, const std::string& file, std::string path)
        : j_(&j), file_(&file), path_(std::move(path)) {}

    const nlohmann::json& raw() const { return *j_; }
    const std::string& file() const { return *file_; }
    // For messages: keys escaped and cut by printable().
    const std::string& path() const { return path_; }
    // "file: path" (or "file: (top level)"), what an InputError about this value names.
    std::string where() const;

    // Throws InputError "file: path: what (got VALUE)".
    [[noreturn]] void fail(const std::string& what) const;

    double number(double lo, double hi) const;
    std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
    bool boolean() const;
    std::string string() const;
    // One of `names`; returns its index.
    int choice(std::initializer_list<const char*> names) const;
    std::array<double, 3> vec3(double lo, double hi) const;
    std::vector<JsonNode> array(std::size_t min_size, std::size_t max_size) const;

    JsonNode child(const std::string& key) const;
    JsonNode element(std::size_t i) const;

private:
    const nlohmann::json* j_;
    const std::string* file_;
    std::string path_;
};

// An object whose keys are all accounted for. Constructed with the keys it may hold, it
// refuses any other key at once (with the nearest known key suggested), so that a misspelt
// key is reported as unknown before the required key it hides is reported missing; `finish()`
// fails on a key that is known but was not read (one that does not apply to this variant).
// Constructed without a list (objects whose keys are names), only `finish()` checks.
class JsonObject {
public:
    explicit JsonObject(const JsonNode& node);
    JsonObject(const JsonNode& node, std::initializer_list<const char*> known);
    JsonObject(const JsonNode& node, std::vector<std::string> known);
    ~JsonObject() = default;

    const JsonNode& node() const { return node_; }
    bool has(const std::string& key) const;
    JsonNode at(const std::string& key);                 // required
    std::optional<JsonNode> get(const std::string& key); // optional
    std::vector<std::string> keys() const;               // in document order (sorted)
    void finish() const;

private:
    void check_known() const;
    [[noreturn]] void fail_unknown(const std::string& key) const;

    JsonNode node_;
    std::vector<std::string> known_;
    std::set<std::string> used_;
};

// Parses a whole file; InputError on a file that is missing, not a regular file (a folder, a
// FIFO, a device) or larger than kMaxJsonBytes, and on malformed JSON (with line and column)
// or a key given twice in one object (with its JSON path).
nlohmann::json read_json_file(const std::string& path);

} // namespace texsim
