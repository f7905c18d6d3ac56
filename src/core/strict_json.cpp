#include "core/strict_json.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "texsim/error.hpp"

namespace texsim {

namespace {

// The code point of the UTF-8 sequence at s[i] and its length, or length 0 when the bytes
// there are not well-formed UTF-8 (overlong forms, surrogates and values past U+10FFFF
// included).
std::pair<char32_t, std::size_t> decode_utf8(std::string_view s, std::size_t i) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t len = 0;
    char32_t cp = 0, min = 0;
    if (b < 0x80) return {b, 1};
    if (b >= 0xc2 && b <= 0xdf)
        len = 2, cp = b & 0x1f, min = 0x80;
    else if (b >= 0xe0 && b <= 0xef)
        len = 3, cp = b & 0x0f, min = 0x800;
    else if (b >= 0xf0 && b <= 0xf4)
        len = 4, cp = b & 0x07, min = 0x10000;
    else
        return {0, 0};
    if (i + len > s.size()) return {0, 0};
    for (std::size_t k = 1; k < len; ++k) {
        const auto c = static_cast<unsigned char>(s[i + k]);
        if ((c & 0xc0) != 0x80) return {0, 0};
        cp = (cp << 6) | (c & 0x3f);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return {0, 0};
    return {cp, len};
}

// Code points a terminal acts on rather than shows: C1 controls, line and paragraph
// separators, and the bidirectional embeddings, overrides and isolates.
bool is_invisible_control(char32_t cp) {
    return (cp >= 0x80 && cp <= 0x9f) || cp == 0x2028 || cp == 0x2029 ||
           (cp >= 0x200e && cp <= 0x200f) || (cp >= 0x202a && cp <= 0x202e) ||
           (cp >= 0x2066 && cp <= 0x2069);
}

std::string hex_escape(const char* prefix, unsigned v, int digits) {
    static const char* hex = "0123456789abcdef";
    std::string out(prefix);
    for (int d = digits - 1; d >= 0; --d) out += hex[(v >> (4 * d)) & 15];
    return out;
}

// A value's compact JSON text (as dump() gives it), cut after about `budget` bytes without
// building the whole text: a rejected value may be a 64 MiB array.
void bounded_dump(const nlohmann::json& j, std::size_t budget, std::string& out) {
    if (out.size() > budget) return;
    constexpr auto replace = nlohmann::json::error_handler_t::replace;
    if (j.is_string()) {
        const std::string& v = j.get_ref<const std::string&>();
        if (v.size() <= budget) {
            out += j.dump(-1, ' ', false, replace);
            return;
        }
        std::size_t cut = budget;
        while (cut > 0 && (static_cast<unsigned char>(v[cut]) & 0xc0) == 0x80) --cut;
        out += nlohmann::json(v.substr(0, cut)).dump(-1, ' ', false, replace);
        return;
    }
    if (j.is_object()) {
        out += '{';
        bool first = true;
        for (const auto& item : j.items()) {
            if (out.size() > budget) return;
            if (!first) out += ",";
            first = false;
            bounded_dump(nlohmann::json(item.key()), budget, out);
            out += ':';
            bounded_dump(item.value(), budget, out);
        }
        out += '}';
        return;
    }
    if (j.is_array()) {
        out += '[';
        for (std::size_t i = 0; i < j.size(); ++i) {
            if (out.size() > budget) return;
            if (i) out += ',';
            bounded_dump(j[i], budget, out);
        }
        out += ']';
        return;
    }
    out += j.dump(-1, ' ', false, replace);
}

std::string short_dump(const nlohmann::json& j) {
    std::string s;
    bounded_dump(j, 256, s);
    return printable(s);
}

const char* type_name(const nlohmann::json& j) {
    return j.type_name();
}

// Optimal string alignment distance (a transposition counts one edit); keys are short.
std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t k = 0; k <= b.size(); ++k) d[0][k] = k;
    for (std::size_t i = 1; i <= a.size(); ++i)
        for (std::size_t k = 1; k <= b.size(); ++k) {
            const std::size_t cost = a[i - 1] == b[k - 1] ? 0 : 1;
            d[i][k] = std::min({d[i - 1][k] + 1, d[i][k - 1] + 1, d[i - 1][k - 1] + cost});
            if (i > 1 && k > 1 && a[i - 1] == b[k - 2] && a[i - 2] == b[k - 1])
                d[i][k] = std::min(d[i][k], d[i - 2][k - 2] + 1);
        }
    return d[a.size()][b.size()];
}

std::string join_path(const std::string& path, const std::string& key) {
    const std::string k = printable(key);
    return path.empty() ? k : path + "." + k;
}

} // namespace

std::string printable(std::string_view s, std::size_t max_chars) {
    std::string out;
    std::size_t chars = 0;
    for (std::size_t i = 0; i < s.size(); ++chars) {
        if (chars == max_chars) return out + "…";
        const auto [cp, len] = decode_utf8(s, i);
        if (len == 0) {
            out += hex_escape("\\x", static_cast<unsigned char>(s[i]), 2);
            i += 1;
            continue;
        }
        if (cp < 0x20 || cp == 0x7f)
            out += hex_escape("\\x", unsigned(cp), 2);
        else if (is_invisible_control(cp))
            out += hex_escape("\\u", unsigned(cp), 4);
        else
            out.append(s.substr(i, len));
        i += len;
    }
    return out;
}

std::string nearest_key(std::string_view key, const std::vector<std::string>& known) {
    if (key.size() > 64) return "";
    std::string best;
    std::size_t best_d = SIZE_MAX;
    for (const std::string& k : known) {
        std::size_t d = edit_distance(key, k);
        // A known key that begins the given one, or the reverse ("perspective", "persp").
        const std::size_t shorter = std::min(key.size(), k.size());
        if (shorter >= 3 && key.substr(0, shorter) == std::string_view(k).substr(0, shorter))
            d = std::min<std::size_t>(d, 1);
        if (d <= 1 + k.size() / 4 && d < best_d) {
            best = k;
            best_d = d;
        }
    }
    return best;
}

std::string JsonNode::where() const {
    return *file_ + ": " + (path_.empty() ? "(top level)" : path_);
}

void JsonNode::fail(const std::string& what) const {
    throw InputError(where(), what + " (got " + short_dump(*j_) + ")");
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
    return JsonNode(j_->at(key), *file_, join_path(path_, key));
}

JsonNode JsonNode::element(std::size_t i) const {
    return JsonNode(j_->at(i), *file_, path_ + "[" + std::to_string(i) + "]");
}

JsonObject::JsonObject(const JsonNode& node) : node_(node) {
    if (!node.raw().is_object())
        node.fail(std::string("expected an object, not ") + node.raw().type_name());
}

JsonObject::JsonObject(const JsonNode& node, std::initializer_list<const char*> known)
    : JsonObject(node, std::vector<std::string>(known.begin(), known.end())) {}

JsonObject::JsonObject(const JsonNode& node, std::vector<std::string> known)
    : node_(node), known_(std::move(known)) {
    if (!node.raw().is_object())
        node.fail(std::string("expected an object, not ") + node.raw().type_name());
    check_known();
}

void JsonObject::check_known() const {
    for (const auto& item : node_.raw().items())
        if (std::find(known_.begin(), known_.end(), item.key()) == known_.end())
            fail_unknown(item.key());
}

void JsonObject::fail_unknown(const std::string& key) const {
    std::string what = "unknown key";
    const std::string near = nearest_key(key, known_);
    if (!near.empty() && near != key) {
        what += " (did you mean '" + near + "'?)";
    } else if (!known_.empty() && std::find(known_.begin(), known_.end(), key) == known_.end()) {
        std::string list;
        for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
        what += " (expected one of: " + list + ")";
    } else if (!known_.empty()) {
        what += " here (it does not apply to this kind of " +
                std::string(node_.path().empty() ? "document" : "object") + ")";
    }
    throw InputError(node_.file() + ": " + join_path(node_.path(), key), what);
}

bool JsonObject::has(const std::string& key) const {
    return node_.raw().contains(key);
}

JsonNode JsonObject::at(const std::string& key) {
    if (!has(key))
        throw InputError(node_.file() + ": " + join_path(node_.path(), key),
                         "missing required key");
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
    for (const auto& item : node_.raw().items())
        if (!used_.count(item.key())) fail_unknown(item.key());
}

namespace {

// Builds the document like nlohmann's own DOM parser, but knows the JSON path of the value it
// is reading, so that a parse error (a number that overflows to infinity, a syntax error)
// names where it happened.
class PathSax : public nlohmann::json_sax<nlohmann::json> {
public:
    explicit PathSax(std::string file) : file_(std::move(file)) {}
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
        sel_.back() = (sel_.size() > 1 ? "." : "") + printable(k);
        if (stack_.back()->contains(k)) {
            // nlohmann would keep the last value silently; the first might be the one meant.
            throw InputError(where(), "duplicate key (given twice in the same object)");
        }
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
        if (ex.id == 406)
            throw InputError(where(), "non-finite number (got " + printable(token) + ")");
        std::string msg = ex.what();
        // Drop nlohmann's "[json.exception.parse_error.101] " tag; keep line and column. The
        // message quotes the bytes last read, which may be a whole unterminated string.
        if (const auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
        throw InputError(where(), "invalid JSON: " + printable(msg, 200));
    }

private:
    // The file, and the JSON path of the value being read when there is one.
    std::string where() const {
        std::string path;
        for (const std::string& s : sel_) path += s;
        return path.empty() ? file_ : file_ + ": " + path;
    }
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
        if (stack_.size() >= kMaxDepth)
            throw InputError(where(),
                             "JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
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
    std::string file_;
    std::vector<nlohmann::json*> stack_;
    std::vector<std::string> sel_; // per open container: ".key" or "[i]"
    std::string key_;
};

} // namespace

namespace {

[[noreturn]] void fail_file_type(const std::string& name, mode_t mode) {
    if (S_ISDIR(mode)) throw InputError(name, "cannot read: it is a folder, not a file");
    throw InputError(name, "cannot read: not a regular file (a FIFO, socket or device)");
}

// The whole of a regular file of at most kMaxJsonBytes. The type is checked before the open
// (a device is not even opened) and again on the open descriptor, and the open does not wait
// (O_NONBLOCK), so a FIFO put in its place meanwhile is refused too, not waited on.
std::string read_regular_file(const std::string& path) {
    const std::string name = printable_path(path);
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) fail_file_type(name, st.st_mode);
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        const int e = errno;
        throw InputError(name, std::string("cannot open for reading: ") +
                                   (e == ENOENT ? "no such file" : std::strerror(e)));
    }
    struct FdCloser {
        int fd;
        ~FdCloser() { ::close(fd); }
    } closer{fd};
    if (::fstat(fd, &st) != 0)
        throw InputError(name, std::string("cannot stat: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail_file_type(name, st.st_mode);
    const auto too_large = [&] {
        return InputError(name, "file larger than " + std::to_string(kMaxJsonBytes >> 20) +
                                    " MiB (" + std::to_string(kMaxJsonBytes) + " bytes)");
    };
    if (std::uint64_t(st.st_size) > kMaxJsonBytes) throw too_large();
    std::string text;
    text.resize(std::size_t(st.st_size));
    std::size_t got = 0;
    // Read one byte more than the size, to notice a file that grew since fstat.
    while (true) {
        if (got == text.size()) {
            if (text.size() > kMaxJsonBytes) throw too_large();
            text.resize(std::min<std::size_t>(text.size() + 65536, kMaxJsonBytes + 1));
        }
        const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw InputError(name, std::string("read error: ") + std::strerror(errno));
        if (n == 0) break;
        got += std::size_t(n);
    }
    text.resize(got);
    return text;
}

} // namespace

nlohmann::json read_json_file(const std::string& path) {
    const std::string text = read_regular_file(path);
    PathSax sax(printable_path(path));
    nlohmann::json::sax_parse(text, &sax);
    return std::move(sax.result);
}

} // namespace texsim
