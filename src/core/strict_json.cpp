#include "core/strict_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "texsim/error.hpp"

namespace texsim {

namespace {

std::string short_dump(const nlohmann::json& j) {
    std::string s = j.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}

const char* type_name(const nlohmann::json& j) {
    return j.type_name();
}

} // namespace

void JsonNode::fail(const std::string& what) const {
    throw InputError(*file_ + ": " + (path_.empty() ? "(top level)" : path_),
                     what + " (got " + short_dump(*j_) + ")");
}

double JsonNode::number(double lo, double hi) const {
    if (!j_->is_number()) fail(std::string("expected a number, not ") + type_name(*j_));
    const double v = j_->get<double>();
    if (!std::isfinite(v)) fail("non-finite number");
    if (v < lo || v > hi) {
        std::ostringstream s;
        s << "out of range [" << lo << ", " << hi << "]";
        fail(s.str());
    }
    return v;
}

std::int64_t JsonNode::integer(std::int64_t lo, std::int64_t hi) const {
    std::int64_t v = 0;
    if (j_->is_number_integer()) {
        if (j_->is_number_unsigned() && j_->get<std::uint64_t>() > std::uint64_t(INT64_MAX))
            fail("integer too large");
        v = j_->get<std::int64_t>();
    } else if (j_->is_number_float()) {
        const double d = j_->get<double>();
        if (!std::isfinite(d)) fail("non-finite number");
        if (d != std::floor(d) || std::fabs(d) > 9.0e15) fail("expected an integer");
        v = static_cast<std::int64_t>(d);
    } else {
        fail(std::string("expected an integer, not ") + type_name(*j_));
    }
    if (v < lo || v > hi)
        fail("out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

bool JsonNode::boolean() const {
    if (!j_->is_boolean()) fail(std::string("expected true or false, not ") + type_name(*j_));
    return j_->get<bool>();
}

std::string JsonNode::string() const {
    if (!j_->is_string()) fail(std::string("expected a string, not ") + type_name(*j_));
    return j_->get<std::string>();
}

int JsonNode::choice(std::initializer_list<const char*> names) const {
    std::string list;
    for (const char* n : names) list += (list.empty() ? "" : ", ") + std::string(n);
    if (!j_->is_string()) fail("expected one of " + list);
    const std::string s = j_->get<std::string>();
    int i = 0;
    for (const char* n : names) {
        if (s == n) return i;
        ++i;
    }
    fail("expected one of " + list);
}

std::array<double, 3> JsonNode::vec3(double lo, double hi) const {
    const auto e = array(3, 3);
    return {e[0].number(lo, hi), e[1].number(lo, hi), e[2].number(lo, hi)};
}

std::vector<JsonNode> JsonNode::array(std::size_t min_size, std::size_t max_size) const {
    if (!j_->is_array()) fail(std::string("expected an array, not ") + type_name(*j_));
    const std::size_t n = j_->size();
    if (n < min_size || n > max_size) {
        fail(min_size == max_size ? "expected an array of " + std::to_string(min_size) + " elements"
                                  : "expected an array of " + std::to_string(min_size) + " to " +
                                        std::to_string(max_size) + " elements");
    }
    std::vector<JsonNode> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) out.push_back(element(i));
    return out;
}

JsonNode JsonNode::child(const std::string& key) const {
    return JsonNode(j_->at(key), *file_, path_.empty() ? key : path_ + "." + key);
}

JsonNode JsonNode::element(std::size_t i) const {
    return JsonNode(j_->at(i), *file_, path_ + "[" + std::to_string(i) + "]");
}

JsonObject::JsonObject(const JsonNode& node) : node_(node) {
    if (!node.raw().is_object())
        node.fail(std::string("expected an object, not ") + node.raw().type_name());
}

bool JsonObject::has(const std::string& key) const {
    return node_.raw().contains(key);
}

JsonNode JsonObject::at(const std::string& key) {
    if (!has(key)) {
        throw InputError(node_.file() + ": " +
                             (node_.path().empty() ? key : node_.path() + "." + key),
                         "missing required key");
    }
    used_.insert(key);
    return node_.child(key);
}

std::optional<JsonNode> JsonObject::get(const std::string& key) {
    if (!has(key)) return std::nullopt;
    used_.insert(key);
    return node_.child(key);
}

std::vector<std::string> JsonObject::keys() const {
    std::vector<std::string> k;
    for (const auto& item : node_.raw().items()) k.push_back(item.key());
    return k;
}

void JsonObject::finish() const {
    for (const auto& item : node_.raw().items()) {
        if (!used_.count(item.key())) {
            const std::string p =
                node_.path().empty() ? item.key() : node_.path() + "." + item.key();
            throw InputError(node_.file() + ": " + p, "unknown key");
        }
    }
}

namespace {

// Builds the document like nlohmann's own DOM parser, but knows the JSON path of the value it
// is reading, so that a parse error (a number that overflows to infinity, a syntax error)
// names where it happened.
class PathSax : public nlohmann::json_sax<nlohmann::json> {
public:
    explicit PathSax(const std::string& file) : file_(file) {}
    nlohmann::json result;

    bool null() override { return put(nullptr); }
    bool boolean(bool v) override { return put(v); }
    bool number_integer(number_integer_t v) override { return put(v); }
    bool number_unsigned(number_unsigned_t v) override { return put(v); }
    bool number_float(number_float_t v, const string_t&) override { return put(v); }
    bool string(string_t& v) override { return put(v); }
    bool binary(binary_t& v) override { return put(nlohmann::json::binary(v)); }
    bool start_object(std::size_t) override { return open(nlohmann::json::object()); }
    bool key(string_t& k) override {
        sel_.back() = (sel_.size() > 1 ? "." : "") + k;
        key_ = k;
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(nlohmann::json::array()); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string& token,
                     const nlohmann::detail::exception& ex) override {
        // In an array the failing value is the next element, not yet added.
        if (!stack_.empty() && stack_.back()->is_array())
            sel_.back() = "[" + std::to_string(stack_.back()->size()) + "]";
        std::string where = file_;
        std::string path;
        for (const std::string& s : sel_) path += s;
        if (!path.empty()) where += ": " + path;
        if (ex.id == 406) throw InputError(where, "non-finite number (got " + token + ")");
        std::string msg = ex.what();
        // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep line and column.
        if (const auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
        throw InputError(where, "invalid JSON: " + msg);
    }

private:
    // Where the next value goes; an array's selector becomes the new element's index.
    nlohmann::json* slot() {
        if (stack_.empty()) return &result;
        nlohmann::json& top = *stack_.back();
        if (top.is_object()) return &top[key_];
        sel_.back() = "[" + std::to_string(top.size()) + "]";
        top.push_back(nullptr);
        return &top.back();
    }
    bool put(nlohmann::json v) {
        *slot() = std::move(v);
        return true;
    }
    bool open(nlohmann::json container) {
        // Deeper documents are refused: later steps (error messages quote values) recurse.
        if (stack_.size() >= kMaxDepth) {
            std::string where = file_ + ": ";
            for (const std::string& s : sel_) where += s;
            throw InputError(where,
                             "JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
        }
        nlohmann::json* s = slot();
        *s = std::move(container);
        stack_.push_back(s);
        sel_.emplace_back();
        return true;
    }
    bool close() {
        stack_.pop_back();
        sel_.pop_back();
        return true;
    }

    static constexpr std::size_t kMaxDepth = 64;
    const std::string& file_;
    std::vector<nlohmann::json*> stack_;
    std::vector<std::string> sel_; // per open container: ".key" or "[i]"
    std::string key_;
};

} // namespace

nlohmann::json read_json_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open file for reading");
    std::ostringstream buf;
    buf << in.rdbuf();
    if (in.bad()) throw InputError(path, "read error");
    PathSax sax(path);
    nlohmann::json::sax_parse(buf.str(), &sax);
    return std::move(sax.result);
}

} // namespace texsim
