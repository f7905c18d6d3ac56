// Stage trace writer and reader (docs/trace_format.md).
#include "texsim/trace.hpp"

#include "core/zstd_stream.hpp"
#include "texsim/error.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace texsim::trace {

namespace {

constexpr int kMaxFrame = 1 << 20; // frame width and height
constexpr int kMaxPointPos = 1024; // |int_bits| and |frac_bits|
constexpr char kMagic[] = "texsim-trace";
constexpr char kHexDigits[] = "0123456789abcdef";
// Reader buffer limit: the longest line, its LF and room for one more read.
constexpr std::size_t kBufferMax = kMaxLineLength + 1 + (std::size_t(1) << 16);

std::string quote(std::string_view s) {
    constexpr std::size_t kShown = 40;
    std::string q = "'";
    for (const char c : s.substr(0, kShown)) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f) {
            q += "\\x";
            q += kHexDigits[u >> 4];
            q += kHexDigits[u & 15];
        } else {
            q += c;
        }
    }
    if (s.size() > kShown) q += "...";
    return q + "'";
}

// Stage and field names: [A-Za-z_][A-Za-z0-9_.]*.
bool is_name(std::string_view s) {
    if (s.empty()) return false;
    const auto alpha = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    };
    if (!alpha(s[0])) return false;
    return std::all_of(s.begin(), s.end(),
                       [&](char c) { return alpha(c) || (c >= '0' && c <= '9') || c == '.'; });
}

// Model version and meta keys: non-empty, no spaces or control characters.
bool is_token(std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return u > 0x20 && u != 0x7f;
    });
}

// Free text (scene, meta values): no control characters but tab.
bool is_text(std::string_view s) {
    return std::all_of(s.begin(), s.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return (u >= 0x20 && u != 0x7f) || c == '\t';
    });
}

int hex_digits(int width) {
    return (width + 3) / 4;
}

std::size_t decimal_digits(std::uint64_t v) {
    std::size_t n = 1;
    while (v >= 10) v /= 10, ++n;
    return n;
}

// Parses a decimal integer made of digits only (no sign, no spaces).
template <class T>
bool parse_uint(std::string_view s, T& v) {
    if (s.empty() || s.size() > 20) return false;
    if (!std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; })) return false;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
}

// Parses "[-]digits" into [-kMaxPointPos, kMaxPointPos].
bool parse_point_pos(std::string_view s, int& v) {
    bool neg = false;
    if (!s.empty() && s[0] == '-') neg = true, s.remove_prefix(1);
    if (s.size() > 5 || !parse_uint(s, v) || v > kMaxPointPos) return false;
    if (neg) v = -v;
    return true;
}

// "s16.8" -> field; returns an error message or "".
std::string parse_format(std::string_view f, FieldSpec& spec) {
    const std::string bad = "bad format " + quote(f) + " for field '" + spec.name +
                            "' (expected s|u INT.FRAC, e.g. s16.8 or u0.8)";
    if (f.size() < 4 || (f[0] != 's' && f[0] != 'u')) return bad;
    spec.is_signed = f[0] == 's';
    f.remove_prefix(1);
    const auto dot = f.find('.');
    if (dot == std::string_view::npos) return bad;
    if (!parse_point_pos(f.substr(0, dot), spec.int_bits) ||
        !parse_point_pos(f.substr(dot + 1), spec.frac_bits))
        return bad;
    if (spec.width() < 1 || spec.width() > 64)
        return "field '" + spec.name + "' format " + spec.format() + " is " +
               std::to_string(spec.width()) + " bits wide (1..64 allowed)";
    return "";
}

// Checks everything a Writer needs of a header; returns an error message or "".
std::string check_header(const Header& h) {
    if (!is_token(h.model_version) || h.model_version.size() > kMaxLineLength - 8)
        return "model version " + quote(h.model_version) + " must be one token";
    if (!is_text(h.scene) || h.scene.size() > kMaxLineLength - 8)
        return "scene " + quote(h.scene) + " has control characters or is too long";
    if (h.width < 1 || h.width > kMaxFrame || h.height < 1 || h.height > kMaxFrame)
        return "frame size " + std::to_string(h.width) + "x" + std::to_string(h.height) +
               " out of range (1.." + std::to_string(kMaxFrame) + ")";
    if (h.stages.empty()) return "a trace needs at least one stage";
    for (std::size_t i = 0; i < h.stages.size(); ++i) {
        const StageSpec& s = h.stages[i];
        if (!is_name(s.name)) return "bad stage name " + quote(s.name);
        for (std::size_t j = 0; j < i; ++j)
            if (h.stages[j].name == s.name) return "duplicate stage '" + s.name + "'";
        if (s.fields.empty()) return "stage '" + s.name + "' has no fields";
        std::size_t line = 6 + s.name.size(), record = 0;
        for (std::size_t k = 0; k < s.fields.size(); ++k) {
            const FieldSpec& f = s.fields[k];
            if (!is_name(f.name))
                return "bad field name " + quote(f.name) + " in stage '" + s.name + "'";
            for (std::size_t j = 0; j < k; ++j)
                if (s.fields[j].name == f.name)
                    return "duplicate field '" + f.name + "' in stage '" + s.name + "'";
            if (std::abs(f.int_bits) > kMaxPointPos || std::abs(f.frac_bits) > kMaxPointPos ||
                f.width() < 1 || f.width() > 64)
                return "field '" + f.name + "' of stage '" + s.name + "' has format " + f.format() +
                       " (width must be 1..64)";
            line += 2 + f.name.size() + f.format().size();
            record += 2 + f.name.size() + static_cast<std::size_t>(hex_digits(f.width()));
        }
        record += s.name.size() + 2 + decimal_digits(static_cast<std::uint64_t>(h.width)) +
                  decimal_digits(static_cast<std::uint64_t>(h.height));
        if (line > kMaxLineLength || record > kMaxLineLength)
            return "stage '" + s.name + "' has too many fields for a trace line";
    }
    for (std::size_t i = 0; i < h.meta.size(); ++i) {
        const auto& [k, v] = h.meta[i];
        if (!is_token(k)) return "meta key " + quote(k) + " must be one token";
        if (!is_text(v) || k.size() + v.size() > kMaxLineLength - 8)
            return "meta '" + k + "' value has control characters or is too long";
        for (std::size_t j = 0; j < i; ++j)
            if (h.meta[j].first == k) return "duplicate meta key '" + k + "'";
    }
    return "";
}

std::string hash_hex(std::uint64_t v) {
    std::string s(16, '0');
    for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = kHexDigits[v & 15];
    return s;
}

} // namespace

// ---------------------------------------------------------------------------------------
// FieldSpec, Header

std::string FieldSpec::format() const {
    return (is_signed ? "s" : "u") + std::to_string(int_bits) + "." + std::to_string(frac_bits);
}

std::uint64_t FieldSpec::mask() const {
    const int w = width();
    if (w < 1 || w > 64) return 0;
    return w == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << w) - 1;
}

std::int64_t FieldSpec::raw(std::uint64_t bits) const {
    const int w = width();
    bits &= mask();
    if (is_signed && w >= 1 && w < 64 && ((bits >> (w - 1)) & 1)) bits |= ~mask();
    return static_cast<std::int64_t>(bits); // modular conversion (C++20)
}

double FieldSpec::value(std::uint64_t bits) const {
    const double v =
        is_signed ? static_cast<double>(raw(bits)) : static_cast<double>(bits & mask());
    return std::ldexp(v, -frac_bits);
}

std::uint64_t FieldSpec::pack(std::int64_t r) const {
    const int w = width();
    bool ok = w >= 1 && w <= 64;
    if (ok && is_signed && w < 64) {
        const std::int64_t half = std::int64_t(1) << (w - 1);
        ok = r >= -half && r < half;
    } else if (ok && !is_signed) {
        ok = r >= 0 && (w >= 63 || r < (std::int64_t(1) << w));
    }
    if (!ok)
        throw std::logic_error("trace: raw value " + std::to_string(r) + " does not fit field '" +
                               name + "' (" + format() + ")");
    return static_cast<std::uint64_t>(r) & mask();
}

std::size_t Header::find_stage(const std::string& n) const {
    for (std::size_t i = 0; i < stages.size(); ++i)
        if (stages[i].name == n) return i;
    return stages.size();
}

// ---------------------------------------------------------------------------------------
// Writer

struct Writer::Impl {
    // A stage's record after "x y": its text with the hex digits left blank
    // (" name f0=___ f1=_ …\n"), copied whole and then filled in.
    struct StageOut {
        std::string text;
        std::vector<std::uint32_t> at; // offset of each field's digits in `text`
        std::vector<int> digits;
        std::vector<std::uint64_t> masks;
        std::size_t max_len = 0; // longest record line, newline included
    };

    Header h;
    std::string path, tmp;
    int fd = -1;
    bool direct = false, sealed = false, committed = false, failed = false;
    Writer::Piece piece;
    std::vector<char> buf;
    std::size_t used = 0;
    std::uint64_t count = 0;
    std::vector<StageOut> out;
    std::unique_ptr<ZstdEncoder> zstd; // a name ending in .zst: compressed as it is flushed

    ~Impl() {
        if (fd >= 0) ::close(fd);
        if (!committed && !direct && !tmp.empty()) ::unlink(tmp.c_str());
    }

    [[noreturn]] void io_fail(int err, const std::string& what) {
        failed = true;
        throw InputError(path, what + ": " + std::strerror(err));
    }

    void append(std::string_view s) {
        if (buf.size() - used < s.size()) flush();
        if (buf.size() - used < s.size()) { // header line longer than the buffer
            buf.resize(used + s.size());
        }
        std::memcpy(buf.data() + used, s.data(), s.size());
        used += s.size();
    }

    void flush() {
        const std::size_t size = used;
        used = 0;
        if (zstd)
            zstd->compress(buf.data(), size,
                           [this](const char* p, std::size_t n) { output(p, n); });
        else
            output(buf.data(), size);
    }

    void output(const char* data, std::size_t size) {
        std::size_t done = 0;
        while (done < size) {
            const ssize_t n = ::write(fd, data + done, size - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                const int err = n == 0 ? EIO : errno;
                io_fail(err, "write to " + (direct ? path : tmp) + " failed");
            }
            done += static_cast<std::size_t>(n);
        }
    }
};

// No file: the Writer picks one itself (PATH.tmp.<pid>, or PATH in place if it is no regular file).
Writer::Writer(const std::string& path, Header h)
    : Writer(Destination{path, "", true}, std::move(h)) {}

Writer::Writer(const Destination& d, Header h) : Writer(d, std::move(h), Piece{}) {}

Writer::Writer(const Destination& d, Header h, Piece piece) : impl_(std::make_unique<Impl>()) {
    const std::string& path = d.name;
    if (const std::string e = check_header(h); !e.empty())
        throw std::logic_error("trace::Writer(" + path + "): " + e);
    if (path.empty()) throw InputError("trace", "empty output path");
    Impl& m = *impl_;
    m.h = std::move(h);
    m.path = path;
    m.piece = piece;
    m.buf.resize(std::size_t(2) * kMaxLineLength);
    if (is_zstd_name(path)) m.zstd = std::make_unique<ZstdEncoder>();
    for (const StageSpec& s : m.h.stages) {
        Impl::StageOut so;
        so.text = " " + s.name;
        for (const FieldSpec& f : s.fields) {
            so.text += " " + f.name + "=";
            so.at.push_back(std::uint32_t(so.text.size()));
            so.digits.push_back(hex_digits(f.width()));
            so.masks.push_back(f.mask());
            so.text.append(std::size_t(so.digits.back()), '0');
        }
        so.text += "\n";
        so.max_len = decimal_digits(static_cast<std::uint64_t>(m.h.width)) +
                     decimal_digits(static_cast<std::uint64_t>(m.h.height)) + 1 + so.text.size();
        m.out.push_back(std::move(so));
    }

    struct stat st {};
    const bool managed = !d.file.empty();
    m.direct = managed || (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode));
    if (m.direct) {
        const int flags = managed && d.create ? O_CREAT | O_TRUNC : managed ? O_APPEND : 0;
        m.fd = ::open((managed ? d.file : path).c_str(), O_WRONLY | O_CLOEXEC | flags, 0666);
        if (m.fd < 0) {
            const int err = errno;
            m.io_fail(err, "cannot open for writing");
        }
    } else {
        m.tmp = path + ".tmp." + std::to_string(::getpid());
        m.fd = ::open(m.tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
        if (m.fd < 0) {
            const int err = errno;
            m.tmp.clear(); // nothing to remove
            m.io_fail(err, "cannot create the trace");
        }
    }

    if (!m.piece.header) return;
    std::string head = std::string(kMagic) + " " + std::to_string(kFormatVersion) + "\n";
    head += "model " + m.h.model_version + "\n";
    head += "config " + hash_hex(m.h.config_hash) + "\n";
    head += m.h.scene.empty() ? "scene\n" : "scene " + m.h.scene + "\n";
    head += "frame " + std::to_string(m.h.width) + " " + std::to_string(m.h.height) + "\n";
    m.append(head);
    for (const StageSpec& s : m.h.stages) {
        std::string line = "stage " + s.name;
        for (const FieldSpec& f : s.fields) line += " " + f.name + ":" + f.format();
        m.append(line + "\n");
    }
    for (const auto& [k, v] : m.h.meta) m.append("meta " + k + (v.empty() ? "" : " " + v) + "\n");
    m.append("records\n");
}

Writer::~Writer() = default;
Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&&) noexcept = default;

void Writer::write(int x, int y, std::size_t stage, std::span<const std::uint64_t> bits) {
    if (!impl_) throw std::logic_error("trace::Writer: use of a moved-from writer");
    Impl& m = *impl_;
    if (m.sealed) throw std::logic_error("trace::Writer: write() after seal()");
    if (m.failed) throw InputError(m.path, "an earlier write to the trace failed");
    if (stage >= m.out.size())
        throw std::logic_error("trace::Writer: stage index " + std::to_string(stage) +
                               " out of range");
    const Impl::StageOut& so = m.out[stage];
    if (x < 0 || x >= m.h.width || y < 0 || y >= m.h.height)
        throw std::logic_error("trace::Writer: pixel (" + std::to_string(x) + ", " +
                               std::to_string(y) + ") outside the frame");
    if (bits.size() != so.digits.size())
        throw std::logic_error("trace::Writer: stage '" + m.h.stages[stage].name + "' has " +
                               std::to_string(so.digits.size()) + " fields, got " +
                               std::to_string(bits.size()) + " values");
    for (std::size_t i = 0; i < bits.size(); ++i)
        if (bits[i] & ~so.masks[i]) {
            const FieldSpec& f = m.h.stages[stage].fields[i];
            throw std::logic_error("trace::Writer: value 0x" + hash_hex(bits[i]) +
                                   " does not fit field '" + f.name + "' (" + f.format() +
                                   ") of stage '" + m.h.stages[stage].name + "'");
        }

    if (m.buf.size() - m.used < so.max_len) m.flush();
    char* p = m.buf.data() + m.used;
    char* const end = m.buf.data() + m.buf.size();
    p = std::to_chars(p, end, x).ptr;
    *p++ = ' ';
    p = std::to_chars(p, end, y).ptr;
    std::memcpy(p, so.text.data(), so.text.size());
    // Two digits per step from a table of the 256 byte values.
    static constexpr auto kPairs = [] {
        std::array<char, 512> t{};
        for (int b = 0; b < 256; ++b) {
            t[std::size_t(2 * b)] = kHexDigits[b >> 4];
            t[std::size_t(2 * b + 1)] = kHexDigits[b & 15];
        }
        return t;
    }();
    for (std::size_t i = 0; i < bits.size(); ++i) {
        char* const q = p + so.at[i];
        std::uint64_t v = bits[i];
        int d = so.digits[i];
        for (; d >= 2; d -= 2, v >>= 8) std::memcpy(q + d - 2, &kPairs[2 * (v & 0xFF)], 2);
        if (d == 1) q[0] = kHexDigits[v & 15];
    }
    p += so.text.size();
    m.used = static_cast<std::size_t>(p - m.buf.data());
    ++m.count;
}

void Writer::add_earlier_records(std::uint64_t n) {
    if (!impl_) throw std::logic_error("trace::Writer: use of a moved-from writer");
    if (impl_->sealed) throw std::logic_error("trace::Writer: add_earlier_records() after seal()");
    impl_->count += n;
}

void Writer::seal() {
    if (!impl_) throw std::logic_error("trace::Writer: use of a moved-from writer");
    Impl& m = *impl_;
    if (m.sealed) throw std::logic_error("trace::Writer: seal() called twice");
    if (m.failed) throw InputError(m.path, "an earlier write to the trace failed");
    if (m.piece.trailer) m.append("end " + std::to_string(m.count) + "\n");
    m.flush();
    if (m.zstd) m.zstd->end([&m](const char* p, std::size_t n) { m.output(p, n); });
    const int fd = m.fd;
    m.fd = -1;
    if (::close(fd) != 0) {
        const int err = errno;
        m.io_fail(err, "closing " + (m.direct ? m.path : m.tmp) + " failed");
    }
    m.sealed = true;
}

void Writer::publish() {
    if (!impl_) throw std::logic_error("trace::Writer: use of a moved-from writer");
    Impl& m = *impl_;
    if (!m.sealed) throw std::logic_error("trace::Writer: publish() before seal()");
    if (m.committed) return;
    if (!m.direct && ::rename(m.tmp.c_str(), m.path.c_str()) != 0) {
        const int err = errno;
        m.io_fail(err, "cannot rename " + m.tmp + " onto the trace");
    }
    m.committed = true;
}

const Header& Writer::header() const {
    return impl_->h;
}
std::uint64_t Writer::records() const {
    return impl_->count;
}

// ---------------------------------------------------------------------------------------
// Reader

struct Reader::Impl {
    std::unique_ptr<std::ifstream> file;
    std::unique_ptr<ZstdInput> decoded; // of `file`, when the name ends in .zst
    std::istream* in = nullptr;
    std::string name;
    Header h;
    std::vector<char> buf;
    std::size_t pos = 0, end = 0, scanned = 0;
    bool eof = false, done = false;
    std::uint64_t line = 0, count = 0;
    std::size_t last_stage = 0;
    std::vector<std::string_view> tok;
    std::optional<InputError> error;

    [[noreturn]] void fail(const std::string& what) const { fail_at(line, what); }
    [[noreturn]] void fail_at(std::uint64_t l, const std::string& what) const {
        throw InputError(name + ":" + std::to_string(l), what);
    }

    // The next line without its LF; false at a clean end of file.
    bool next_line(std::string_view& out) {
        for (;;) {
            const char* base = buf.data();
            const void* nl = std::memchr(base + pos + scanned, '\n', end - pos - scanned);
            if (nl) {
                const auto e = static_cast<std::size_t>(static_cast<const char*>(nl) - base);
                out = std::string_view(base + pos, e - pos);
                pos = e + 1;
                scanned = 0;
                ++line;
                if (out.size() > kMaxLineLength)
                    fail("line longer than " + std::to_string(kMaxLineLength) + " bytes");
                if (!out.empty() && out.back() == '\r')
                    fail("carriage return at end of line (trace lines end with LF only)");
                return true;
            }
            scanned = end - pos;
            if (scanned > kMaxLineLength)
                fail_at(line + 1, "line longer than " + std::to_string(kMaxLineLength) + " bytes");
            if (eof) {
                if (scanned == 0) return false;
                fail_at(line + 1, "incomplete last line (no newline at end of file; trace "
                                  "truncated?)");
            }
            if (pos > 0) {
                std::memmove(buf.data(), buf.data() + pos, end - pos);
                end -= pos;
                pos = 0;
            }
            if (end == buf.size()) buf.resize(std::min(2 * buf.size(), kBufferMax));
            in->read(buf.data() + end, static_cast<std::streamsize>(buf.size() - end));
            const std::streamsize n = in->gcount();
            if (in->bad()) fail_at(line + 1, "read error");
            if (n <= 0 || in->eof()) eof = true;
            end += static_cast<std::size_t>(std::max<std::streamsize>(n, 0));
            if (line == 0 && has_zstd_magic(std::string_view(buf.data(), end)))
                fail_at(1, "zstd-compressed data (a compressed trace's name ends in .zst)");
        }
    }

    // Splits on single spaces; empty tokens (double, leading or trailing spaces) are errors.
    void split(std::string_view s) {
        tok.clear();
        const char* b = s.data();
        const char* const e = b + s.size();
        for (const char* p = b; p != e; ++p) {
            if (*p != ' ') continue;
            if (p == b) fail("empty token (leading, trailing or double space)");
            tok.emplace_back(b, static_cast<std::size_t>(p - b));
            b = p + 1;
        }
        if (b == e) fail("empty token (leading, trailing or double space)");
        tok.emplace_back(b, static_cast<std::size_t>(e - b));
    }

    void parse_header();
    void parse_stage(std::string_view rest);
    bool parse_record(std::string_view l, Record& r);
};

void Reader::Impl::parse_header() {
    buf.resize(std::size_t(1) << 16); // grows up to kBufferMax for long lines
    std::string_view l;
    if (!next_line(l)) fail_at(1, "empty file (not a texsim trace)");
    const std::string magic = std::string(kMagic) + " " + std::to_string(kFormatVersion);
    if (l != magic) {
        if (l.substr(0, sizeof kMagic) == std::string(kMagic) + " ")
            fail("unsupported trace format version " + quote(l.substr(sizeof kMagic)) +
                 " (this reader reads version " + std::to_string(kFormatVersion) + ")");
        fail("bad magic " + quote(l) + " (not a texsim trace; expected '" + magic + "')");
    }
    static constexpr std::array<std::string_view, 4> kOrder = {"model", "config", "scene", "frame"};
    std::size_t next = 0; // index into kOrder; 4 = stages
    for (;;) {
        if (!next_line(l))
            fail_at(line + 1, "unexpected end of file in the header (expected '" +
                                  std::string(next < kOrder.size() ? kOrder[next] : "records") +
                                  "')");
        const std::size_t sp = l.find(' ');
        const std::string_view key = l.substr(0, sp);
        const std::string_view rest = sp == std::string_view::npos ? "" : l.substr(sp + 1);
        if (key == "meta") {
            const std::size_t ks = rest.find(' ');
            const std::string_view k = rest.substr(0, ks);
            const std::string_view v = ks == std::string_view::npos ? "" : rest.substr(ks + 1);
            if (!is_token(k)) fail("bad meta line (expected 'meta KEY VALUE...')");
            if (!is_text(v)) fail("control character in meta value");
            for (const auto& [mk, mv] : h.meta)
                if (mk == k) fail("duplicate meta key '" + mk + "'");
            h.meta.emplace_back(std::string(k), std::string(v));
            continue;
        }
        if (next < kOrder.size() && key != kOrder[next]) {
            if (std::find(kOrder.begin(), kOrder.end(), key) != kOrder.end() || key == "stage" ||
                key == "records")
                fail("expected the '" + std::string(kOrder[next]) + "' line, got " + quote(key));
            fail("unknown header line " + quote(l) + " (expected '" + std::string(kOrder[next]) +
                 "')");
        }
        if (next == kOrder.size() && std::find(kOrder.begin(), kOrder.end(), key) != kOrder.end())
            fail("duplicate '" + std::string(key) + "' line");
        if (key == "model") {
            if (!is_token(rest)) fail("bad model version " + quote(rest) + " (one token)");
            h.model_version = rest;
        } else if (key == "config") {
            if (rest.size() != 16 || !std::all_of(rest.begin(), rest.end(), [](char c) {
                    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
                }))
                fail("bad config hash " + quote(rest) + " (16 lowercase hex digits)");
            std::from_chars(rest.data(), rest.data() + rest.size(), h.config_hash, 16);
        } else if (key == "scene") {
            if (!is_text(rest)) fail("control character in the scene name");
            h.scene = rest;
        } else if (key == "frame") {
            if (sp == std::string_view::npos)
                fail("bad frame line (expected 'frame WIDTH HEIGHT')");
            split(rest);
            if (tok.size() != 2 || !parse_uint(tok[0], h.width) || !parse_uint(tok[1], h.height) ||
                h.width < 1 || h.height < 1 || h.width > kMaxFrame || h.height > kMaxFrame)
                fail("bad frame line " + quote(l) + " (expected 'frame WIDTH HEIGHT', 1.." +
                     std::to_string(kMaxFrame) + ")");
        } else if (key == "stage") {
            parse_stage(rest);
        } else if (key == "records") {
            if (l != "records") fail("junk after 'records'");
            if (h.stages.empty()) fail("no stage declared before 'records'");
            return;
        } else if (key == "end") {
            fail("trailer 'end' before 'records' (header incomplete)");
        } else {
            fail("unknown header line " + quote(l) + " (expected 'stage', 'meta' or 'records')");
        }
        if (next < kOrder.size()) ++next;
    }
}

void Reader::Impl::parse_stage(std::string_view rest) {
    if (rest.empty()) fail("bad stage line (expected 'stage NAME FIELD:FORMAT...')");
    split(rest);
    StageSpec s;
    s.name = tok[0];
    if (!is_name(s.name)) fail("bad stage name " + quote(tok[0]));
    if (h.find_stage(s.name) != h.stages.size()) fail("duplicate stage '" + s.name + "'");
    if (tok.size() < 2) fail("stage '" + s.name + "' declares no fields");
    for (std::size_t i = 1; i < tok.size(); ++i) {
        const std::size_t c = tok[i].find(':');
        if (c == std::string_view::npos)
            fail("bad field declaration " + quote(tok[i]) + " in stage '" + s.name +
                 "' (expected NAME:FORMAT)");
        FieldSpec f;
        f.name = tok[i].substr(0, c);
        if (!is_name(f.name))
            fail("bad field name " + quote(f.name) + " in stage '" + s.name + "'");
        for (const FieldSpec& g : s.fields)
            if (g.name == f.name)
                fail("duplicate field '" + f.name + "' in stage '" + s.name + "'");
        if (const std::string e = parse_format(tok[i].substr(c + 1), f); !e.empty()) fail(e);
        s.fields.push_back(std::move(f));
    }
    h.stages.push_back(std::move(s));
}

// Parses one records-section line: a record (true) or the trailer (false).
bool Reader::Impl::parse_record(std::string_view l, Record& r) {
    if (l.empty()) fail("empty line in the records");
    split(l);
    if (tok[0] == "end") {
        std::uint64_t n = 0;
        if (tok.size() != 2 || !parse_uint(tok[1], n)) fail("bad trailer (expected 'end N')");
        if (n != count)
            fail("record count mismatch: the trailer says " + std::to_string(n) +
                 ", the trace has " + std::to_string(count) + " records (truncated?)");
        return false;
    }
    if (tok.size() < 3 || tok[0][0] < '0' || tok[0][0] > '9')
        fail("expected a record 'X Y STAGE FIELD=HEX...' or the trailer 'end N', got " + quote(l));
    if (!parse_uint(tok[0], r.x) || r.x >= h.width)
        fail("x coordinate " + quote(tok[0]) + " outside the frame (width " +
             std::to_string(h.width) + ")");
    if (!parse_uint(tok[1], r.y) || r.y >= h.height)
        fail("y coordinate " + quote(tok[1]) + " outside the frame (height " +
             std::to_string(h.height) + ")");
    const std::size_t ns = h.stages.size();
    std::size_t si = ns;
    for (std::size_t k = 0; k < ns; ++k) { // records usually cycle through the stages
        const std::size_t c = (last_stage + 1 + k) % ns;
        if (h.stages[c].name == tok[2]) {
            si = c;
            break;
        }
    }
    if (si == ns) fail("unknown stage " + quote(tok[2]));
    last_stage = si;
    const StageSpec& s = h.stages[si];
    r.stage = si;
    r.bits.resize(s.fields.size());
    for (std::size_t i = 0; i < s.fields.size(); ++i) {
        const FieldSpec& f = s.fields[i];
        if (3 + i >= tok.size())
            fail("stage '" + s.name + "' record is missing field '" + f.name + "'");
        const std::string_view t = tok[3 + i];
        const std::size_t eq = t.find('=');
        const std::string_view fname = t.substr(0, eq);
        if (eq == std::string_view::npos)
            fail("bad field " + quote(t) + " (expected " + f.name + "=HEX)");
        if (fname != f.name) {
            for (const FieldSpec& g : s.fields)
                if (g.name == fname)
                    fail("field '" + g.name + "' out of order in stage '" + s.name +
                         "' (expected '" + f.name + "')");
            fail("unknown field " + quote(fname) + " in stage '" + s.name + "' (expected '" +
                 f.name + "')");
        }
        const std::string_view hex = t.substr(eq + 1);
        std::uint64_t v = 0;
        for (const char c : hex) { // v wraps (harmlessly) if there are too many digits
            if (c >= '0' && c <= '9') {
                v = (v << 4) | static_cast<std::uint64_t>(c - '0');
            } else if (c >= 'a' && c <= 'f') {
                v = (v << 4) | static_cast<std::uint64_t>(c - 'a' + 10);
            } else if (c >= 'A' && c <= 'F') {
                fail("uppercase hex in field '" + f.name + "' value " + quote(hex) +
                     " (must be lowercase)");
            } else {
                fail("non-hex digit in field '" + f.name + "' value " + quote(hex));
            }
        }
        const auto nd = static_cast<std::size_t>(hex_digits(f.width()));
        if (hex.size() != nd)
            fail("field '" + f.name + "' value " + quote(hex) + " has " +
                 std::to_string(hex.size()) + " hex digits, expected " + std::to_string(nd) +
                 " for " + f.format());
        if (!f.fits(v))
            fail("field '" + f.name + "' value 0x" + std::string(hex) + " too wide for " +
                 f.format() + " (" + std::to_string(f.width()) + " bits)");
        r.bits[i] = v;
    }
    if (tok.size() > 3 + s.fields.size())
        fail("extra token " + quote(tok[3 + s.fields.size()]) + " after the last field of stage '" +
             s.name + "'");
    return true;
}

Reader::Reader(std::istream& in, std::string name) : impl_(std::make_unique<Impl>()) {
    impl_->in = &in;
    impl_->name = std::move(name);
    impl_->parse_header();
}

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
    impl_->name = path;
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError(path, "cannot read the trace: is a directory");
    impl_->file = std::make_unique<std::ifstream>(path, std::ios::binary);
    if (!*impl_->file) {
        const int err = errno;
        throw InputError(path, std::string("cannot open the trace: ") + std::strerror(err));
    }
    impl_->in = impl_->file.get();
    if (is_zstd_name(path)) {
        impl_->decoded = std::make_unique<ZstdInput>(*impl_->file, path);
        impl_->in = impl_->decoded.get();
    }
    impl_->parse_header();
}

Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

bool Reader::next(Record& r) {
    Impl& m = *impl_;
    if (m.error) throw *m.error;
    if (m.done) return false;
    try {
        std::string_view l;
        if (!m.next_line(l))
            m.fail_at(m.line + 1, "unexpected end of file: missing trailer 'end " +
                                      std::to_string(m.count) + "' (trace truncated?)");
        if (m.parse_record(l, r)) {
            ++m.count;
            return true;
        }
        if (m.next_line(l)) m.fail("junk after the trailer");
        m.done = true;
        return false;
    } catch (const InputError& e) {
        m.error = e;
        throw;
    }
}

const Header& Reader::header() const {
    return impl_->h;
}
const std::string& Reader::name() const {
    return impl_->name;
}
std::uint64_t Reader::line() const {
    return impl_->line;
}
std::uint64_t Reader::records() const {
    return impl_->count;
}

std::uint64_t validate(std::istream& in, const std::string& name) {
    Reader r(in, name);
    Record rec;
    while (r.next(rec)) {
    }
    return r.records();
}

} // namespace texsim::trace
