// Stage traces (SPEC §6): one line-oriented text record per pixel per stage, every
// fixed-point field as its two's-complement bit pattern in hex. docs/trace_format.md
// describes the format; `texsim diff` compares two traces with diff_files().
//
// Writer streams records to disk with bounded memory and publishes the file atomically;
// Reader parses and validates a trace from any std::istream (so a fuzzer can drive it) and
// throws texsim::InputError naming "file:line" and the problem on malformed input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace texsim::trace {

inline constexpr int kFormatVersion = 1;
// No line of a trace may be longer than this (header lines and records alike).
inline constexpr std::size_t kMaxLineLength = std::size_t(1) << 20;

// One fixed-point field: value = (bits as a W-bit signed/unsigned integer) · 2^-frac_bits,
// W = int_bits + frac_bits in 1..64. Either part may be negative ("u10.-2" is 8 bits with
// an LSB of 4; "s-2.10" is 8 bits with a range of ±1/8).
struct FieldSpec {
    std::string name;
    int int_bits = 0;
    int frac_bits = 0;
    bool is_signed = false;

    int width() const { return int_bits + frac_bits; }
    std::string format() const; // "s16.8", "u0.8", "u10.-2"
    // All-ones pattern of width() bits (0 if the width is out of range).
    std::uint64_t mask() const;
    bool fits(std::uint64_t bits) const { return (bits & ~mask()) == 0; }
    // The number the pattern stands for (exact up to 53 significant bits).
    double value(std::uint64_t bits) const;
    // The raw integer the pattern stands for, sign-extended if is_signed (for unsigned
    // 64-bit fields, patterns ≥ 2^63 come back as their two's-complement int64).
    std::int64_t raw(std::uint64_t bits) const;
    // The pattern of a raw integer; throws std::logic_error if it is out of the field's range.
    std::uint64_t pack(std::int64_t raw) const;
};

struct StageSpec {
    std::string name;
    std::vector<FieldSpec> fields;
};

struct Header {
    std::string model_version;     // one token, e.g. "0.1.0"
    std::uint64_t config_hash = 0; // 16 hex digits in the file
    std::string scene;             // free text to the end of the line
    int width = 0, height = 0;     // frame size; record coordinates are inside it
    std::vector<StageSpec> stages;
    // `meta KEY VALUE...` lines, in file order; keys are unique tokens, values free text.
    std::vector<std::pair<std::string, std::string>> meta;

    // Index of the stage called `name`, or stages.size() if there is none.
    std::size_t find_stage(const std::string& name) const;
};

struct Record {
    int x = 0, y = 0;
    std::size_t stage = 0;           // index into Header::stages
    std::vector<std::uint64_t> bits; // one pattern per field of that stage, declared order
};

// FieldSpec of a texsim::Fixed type (duck-typed on its int_bits/frac_bits/is_signed).
template <class F>
FieldSpec field(std::string name) {
    return FieldSpec{std::move(name), F::int_bits, F::frac_bits, F::is_signed};
}
// The trace pattern of a texsim::Fixed value.
template <class F>
std::uint64_t bits_of(const F& v) {
    static_assert(F::width <= 64, "trace fields are at most 64 bits wide");
    return static_cast<std::uint64_t>(v.bits());
}

// Streams a trace to PATH.tmp.<pid>; seal() completes it, publish() renames it onto PATH
// (commit() does both). Destroying a Writer that was not published removes the temporary
// file, so PATH is never left half-written, and a run with several outputs seals them all
// before it publishes any. If PATH exists and is not a regular file (a pipe, /dev/stdout, ...) the
// Writer writes to it directly. Memory is bounded: records go through a fixed buffer.
//
// I/O failures (cannot create, write or rename; disk full) throw InputError naming PATH.
// A header the format cannot express and records that do not match the header (stage
// index, coordinates outside the frame, wrong number of values, a value wider than its
// field) are bugs in the caller and throw std::logic_error.
class Writer {
public:
    Writer(const std::string& path, Header h);
    // A Writer whose file the caller manages (the CLI's output rules, docs/outputs.md): it
    // writes `file` — created or truncated when `create`, else opened in place (a pipe, a
    // device) — never renames or removes it, and names `name` in messages. An empty `file` is
    // the constructor above.
    struct Destination {
        std::string name, file;
        bool create = true;
    };
    Writer(const Destination& d, Header h);
    // One of the pieces a trace is split into (a row band, `texsim trace --rows`): concatenated
    // in order they are the trace byte for byte. Only the first piece writes the header and only
    // the last the trailer, whose count then includes the records of the pieces before it
    // (add_earlier_records).
    struct Piece {
        bool header = true, trailer = true;
    };
    Writer(const Destination& d, Header h, Piece piece);
    ~Writer();
    Writer(Writer&&) noexcept;
    Writer& operator=(Writer&&) noexcept;
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    void write(int x, int y, std::size_t stage, std::span<const std::uint64_t> bits);
    void write(int x, int y, std::size_t stage, std::initializer_list<std::uint64_t> bits) {
        write(x, y, stage, std::span<const std::uint64_t>(bits.begin(), bits.size()));
    }
    // Counts n records written by the pieces before this one into the trailer (before seal()).
    void add_earlier_records(std::uint64_t n);
    // Writes the trailer (unless this piece has none), flushes and closes the temporary. No
    // write() after it.
    void seal();
    // Renames the sealed temporary onto PATH (nothing to do when writing to a device).
    void publish();
    void commit() {
        seal();
        publish();
    }

    const Header& header() const;
    std::uint64_t records() const; // written so far

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Parses a trace as a stream: the header in the constructor, one record per next().
// Every defect throws InputError("NAME:LINE", what); after one, next() throws it again.
class Reader {
public:
    // `in` must outlive the Reader and should not have exceptions() enabled.
    Reader(std::istream& in, std::string name);
    explicit Reader(const std::string& path);
    ~Reader();
    Reader(Reader&&) noexcept;
    Reader& operator=(Reader&&) noexcept;
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;

    const Header& header() const;
    // The next record into r (its bits vector is reused); false once the trailer has been
    // read and checked (and on every call after that).
    bool next(Record& r);

    const std::string& name() const;
    std::uint64_t line() const;    // line number of the last line read (1-based)
    std::uint64_t records() const; // records returned so far

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Throws InputError unless the whole stream is a valid trace; returns its record count.
std::uint64_t validate(std::istream& in, const std::string& name);

struct DiffOptions {
    std::size_t max_reported = 10; // divergence lines listed before the summary
};

// Compares trace files a and b (streaming, bounded memory) and writes a report on `out`:
// header notes, the first divergences, a per-stage summary table and a verdict line.
// Returns 0 if equal, 1 if different, 2 on error (message on `err` naming file and line).
int diff_files(const std::string& a, const std::string& b, std::ostream& out, std::ostream& err,
               const DiffOptions& opt = {});
// The same on open streams (names are used in messages).
int diff_streams(std::istream& a, const std::string& name_a, std::istream& b,
                 const std::string& name_b, std::ostream& out, std::ostream& err,
                 const DiffOptions& opt = {});

} // namespace texsim::trace
