// Strict reading of JSON documents: every value is checked for type, range and finiteness,
// every key of an object must be consumed, and each error names the file and the JSON path.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace texsim {

class JsonNode {
public:
    JsonNode(const nlohmann::json& j, const std::string& file, std::string path)
        : j_(&j), file_(&file), path_(std::move(path)) {}

    const nlohmann::json& raw() const { return *j_; }
    const std::string& file() const { return *file_; }
    const std::string& path() const { return path_; }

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

// An object whose keys are all accounted for: `finish()` fails on any key not read.
class JsonObject {
public:
    explicit JsonObject(const JsonNode& node);
    ~JsonObject() = default;

    const JsonNode& node() const { return node_; }
    bool has(const std::string& key) const;
    JsonNode at(const std::string& key);                 // required
    std::optional<JsonNode> get(const std::string& key); // optional
    std::vector<std::string> keys() const;               // in document order (sorted)
    void finish() const;

private:
    JsonNode node_;
    std::set<std::string> used_;
};

// Parses a whole file; InputError on a missing file or malformed JSON (with line, column).
nlohmann::json read_json_file(const std::string& path);

} // namespace texsim
