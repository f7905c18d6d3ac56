// Stage traces: writer/reader round trip, malformed input, truncation, I/O failures, diff.
#include "texsim/error.hpp"
#include "texsim/trace.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace texsim;
using namespace texsim::trace;

namespace {

struct TempDir {
    fs::path dir;
    TempDir() {
        static int n = 0;
        dir = fs::temp_directory_path() /
              ("texsim_test_trace_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    std::string operator/(const std::string& f) const { return (dir / f).string(); }
    std::vector<std::string> files() const {
        std::vector<std::string> v;
        for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename());
        std::sort(v.begin(), v.end());
        return v;
    }
};

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

Header sample_header(int w = 4, int h = 3) {
    Header hd;
    hd.model_version = "0.1.0";
    hd.config_hash = 0x89ab0123cdef4567ULL;
    hd.scene = "scenes/regress/plane checker.json";
    hd.width = w;
    hd.height = h;
    hd.stages = {
        {"persp", {{"u", 16, 8, true}, {"v", 16, 8, true}, {"flags", 4, 0, false}}},
        {"lod",
         {{"lambda", 5, 8, true},
          {"fine", 4, 0, false},
          {"coarse", 4, 0, false},
          {"gamma", 0, 8, false}}},
    };
    hd.meta = {{"compiler", "g++ 12 -O2"}, {"threads", "1"}};
    return hd;
}

// Deterministic per-pixel values; `bump` flips the lowest bit of lod.lambda at that pixel.
void write_sample(const std::string& path, const Header& hd, int bump_x = -1, int bump_y = -1) {
    Writer w(path, hd);
    const FieldSpec& u = hd.stages[0].fields[0];
    const FieldSpec& lam = hd.stages[1].fields[0];
    for (int y = 0; y < hd.height; ++y)
        for (int x = 0; x < hd.width; ++x) {
            w.write(x, y, 0,
                    {u.pack(x * 256 + 0xa2), u.pack(-16 * 256 + y), std::uint64_t(x & 15)});
            std::uint64_t l = lam.pack(15 * 256 + 128 - 64 * x);
            if (x == bump_x && y == bump_y) l ^= 1;
            w.write(x, y, 1, {l, 0, 1, std::uint64_t(0x80 + x)});
        }
    w.commit();
}

// A small valid trace, as text (line numbers in the comments).
const std::string kGood = "texsim-trace 1\n"                                         // 1
                          "model 0.1.0\n"                                            // 2
                          "config 89ab0123cdef4567\n"                                // 3
                          "scene scenes/regress/plane_checker.json\n"                // 4
                          "frame 2 2\n"                                              // 5
                          "stage persp u:s16.8 v:s16.8 flags:u4.0\n"                 // 6
                          "stage lod lambda:s5.8 fine:u4.0 coarse:u4.0 gamma:u0.8\n" // 7
                          "meta seed 42\n"                                           // 8
                          "records\n"                                                // 9
                          "0 0 persp u=0001a2 v=fff000 flags=0\n"                    // 10
                          "0 0 lod lambda=0f80 fine=0 coarse=1 gamma=80\n"           // 11
                          "1 0 persp u=0002a2 v=fff000 flags=1\n"                    // 12
                          "1 0 lod lambda=1fff fine=0 coarse=1 gamma=ff\n"           // 13
                          "end 4\n";                                                 // 14

std::vector<std::string> lines_of(const std::string& t) {
    std::vector<std::string> v;
    std::istringstream in(t);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
}

// kGood with line `n` (1-based) replaced by `text` (or removed if text is "<del>").
std::string edit(int n, const std::string& text) {
    std::string out;
    const auto v = lines_of(kGood);
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (static_cast<int>(i) + 1 == n) {
            if (text != "<del>") out += text + "\n";
        } else {
            out += v[i] + "\n";
        }
    }
    return out;
}

// Reads the whole trace; returns the InputError message or "" if it is valid.
std::string read_error(const std::string& text) {
    std::istringstream in(text);
    try {
        validate(in, "t.trace");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

struct DiffResult {
    int rc;
    std::string out, err;
};

DiffResult run_diff(const std::string& a, const std::string& b, DiffOptions opt = {}) {
    std::ostringstream out, err;
    const int rc = diff_files(a, b, out, err, opt);
    return {rc, out.str(), err.str()};
}

std::size_t count_of(const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
}

} // namespace

TEST_CASE("field formats: width, bit patterns and decoded values") {
    const FieldSpec lam{"lambda", 5, 8, true};
    CHECK(lam.width() == 13);
    CHECK(lam.format() == "s5.8");
    CHECK(lam.mask() == 0x1fff);
    CHECK(lam.pack(-1) == 0x1fff);
    CHECK(lam.raw(0x1fff) == -1);
    CHECK(lam.value(0x1fff) == -1.0 / 256);
    CHECK(lam.value(0x0f80) == 15.5);
    CHECK(lam.pack(-4096) == 0x1000);
    CHECK_THROWS_AS(lam.pack(4096), std::logic_error);
    CHECK_THROWS_AS(lam.pack(-4097), std::logic_error);
    const FieldSpec neg{"n", -2, 10, true}; // 8 bits, |value| < 1/8
    CHECK(neg.format() == "s-2.10");
    CHECK(neg.value(neg.pack(-128)) == -0.125);
    const FieldSpec coarse{"c", 10, -2, false}; // 8 bits, LSB = 4
    CHECK(coarse.format() == "u10.-2");
    CHECK(coarse.value(0xff) == 1020.0);
    CHECK_THROWS_AS(coarse.pack(-1), std::logic_error);
    const FieldSpec wide{"w", 64, 0, false};
    CHECK(wide.mask() == ~std::uint64_t(0));
    CHECK(wide.fits(~std::uint64_t(0)));
    CHECK_FALSE(FieldSpec{"g", 0, 8, false}.fits(0x100));
}

TEST_CASE("writer output is the documented text, and the reader reads it back") {
    TempDir td;
    const std::string path = td / "rt.trace";
    const Header hd = sample_header();
    write_sample(path, hd);
    CHECK(td.files() == std::vector<std::string>{"rt.trace"});

    const std::string text = slurp(path);
    const auto lines = lines_of(text);
    REQUIRE(lines.size() == 10 + 24 + 1);
    CHECK(lines[0] == "texsim-trace 1");
    CHECK(lines[1] == "model 0.1.0");
    CHECK(lines[2] == "config 89ab0123cdef4567");
    CHECK(lines[3] == "scene scenes/regress/plane checker.json");
    CHECK(lines[4] == "frame 4 3");
    CHECK(lines[5] == "stage persp u:s16.8 v:s16.8 flags:u4.0");
    CHECK(lines[6] == "stage lod lambda:s5.8 fine:u4.0 coarse:u4.0 gamma:u0.8");
    CHECK(lines[7] == "meta compiler g++ 12 -O2");
    CHECK(lines[8] == "meta threads 1");
    CHECK(lines[9] == "records");
    CHECK(lines[10] == "0 0 persp u=0000a2 v=fff000 flags=0");
    CHECK(lines[11] == "0 0 lod lambda=0f80 fine=0 coarse=1 gamma=80");
    CHECK(lines[12] == "1 0 persp u=0001a2 v=fff000 flags=1");
    CHECK(lines[17] == "3 0 lod lambda=0ec0 fine=0 coarse=1 gamma=83");
    CHECK(lines[34] == "end 24");
    CHECK(text.back() == '\n');

    Reader r(path);
    const Header& h = r.header();
    CHECK(h.model_version == hd.model_version);
    CHECK(h.config_hash == hd.config_hash);
    CHECK(h.scene == hd.scene);
    CHECK(h.width == 4);
    CHECK(h.height == 3);
    REQUIRE(h.stages.size() == 2);
    CHECK(h.stages[1].name == "lod");
    REQUIRE(h.stages[1].fields.size() == 4);
    CHECK(h.stages[1].fields[0].format() == "s5.8");
    CHECK(h.stages[1].fields[3].name == "gamma");
    CHECK(h.meta == hd.meta);
    Record rec;
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) {
            REQUIRE(r.next(rec));
            CHECK(rec.x == x);
            CHECK(rec.y == y);
            CHECK(rec.stage == 0);
            CHECK(rec.bits == std::vector<std::uint64_t>{std::uint64_t(x * 256 + 0xa2),
                                                         std::uint64_t(0xfff000 + y),
                                                         std::uint64_t(x)});
            REQUIRE(r.next(rec));
            CHECK(rec.stage == 1);
            CHECK(h.stages[1].fields[0].raw(rec.bits[0]) == 15 * 256 + 128 - 64 * x);
        }
    CHECK_FALSE(r.next(rec));
    CHECK_FALSE(r.next(rec)); // stays at the end
    CHECK(r.records() == 24);
}

TEST_CASE("pieces of a trace: header first, trailer last counting every record, joined = whole") {
    TempDir td;
    const Header hd = sample_header();
    write_sample(td / "whole.trace", hd);
    // Rows 0, 1 and 2 as three pieces; the records are those write_sample writes.
    const FieldSpec& u = hd.stages[0].fields[0];
    const FieldSpec& lam = hd.stages[1].fields[0];
    const auto piece = [&](const std::string& name, int y, Writer::Piece p, std::uint64_t earlier) {
        Writer w(Writer::Destination{td / name, td / name, true}, hd, p);
        for (int x = 0; x < hd.width; ++x) {
            w.write(x, y, 0, {u.pack(x * 256 + 0xa2), u.pack(-16 * 256 + y), std::uint64_t(x)});
            w.write(x, y, 1, {lam.pack(15 * 256 + 128 - 64 * x), 0, 1, std::uint64_t(0x80 + x)});
        }
        w.add_earlier_records(earlier);
        w.commit();
        return slurp(td / name);
    };
    const std::string first = piece("0", 0, {true, false}, 0);
    const std::string middle = piece("1", 1, {false, false}, 0);
    const std::string last = piece("2", 2, {false, true}, 16); // rows 0 and 1: 2 × 4 × 2 records
    CHECK(first.rfind("texsim-trace 1\n", 0) == 0);
    CHECK(first.find("end ") == std::string::npos);
    CHECK(middle.rfind("0 1 persp ", 0) == 0);
    CHECK(last.substr(last.size() - 7) == "end 24\n");
    CHECK(first + middle + last == slurp(td / "whole.trace"));
    std::istringstream joined(first + middle + last);
    CHECK(validate(joined, "joined") == 24);
    // A piece alone is no trace.
    std::istringstream alone(first);
    CHECK_THROWS_AS(validate(alone, "first"), InputError);
}

TEST_CASE("extreme formats round trip: 64-bit, negative integer or fraction bits, empty scene") {
    TempDir td;
    Header hd;
    hd.model_version = "x";
    hd.width = 1;
    hd.height = 1;
    hd.stages = {{"s",
                  {{"a", 64, 0, false},
                   {"b", 32, 32, true},
                   {"c", -2, 10, true},
                   {"d", 10, -2, false},
                   {"e", 0, 1, false}}}};
    const std::vector<std::uint64_t> v = {~std::uint64_t(0), std::uint64_t(1) << 63, 0x80, 0xff, 1};
    {
        Writer w(td / "x.trace", hd);
        w.write(0, 0, 0, v);
        w.commit();
    }
    const auto lines = lines_of(slurp(td / "x.trace"));
    CHECK(lines[3] == "scene");
    CHECK(lines[5] == "stage s a:u64.0 b:s32.32 c:s-2.10 d:u10.-2 e:u0.1");
    CHECK(lines[7] == "0 0 s a=ffffffffffffffff b=8000000000000000 c=80 d=ff e=1");
    Reader r(td / "x.trace");
    CHECK(r.header().scene.empty());
    Record rec;
    REQUIRE(r.next(rec));
    CHECK(rec.bits == v);
    CHECK(r.header().stages[0].fields[1].value(rec.bits[1]) == -2147483648.0);
    CHECK_FALSE(r.next(rec));
}

TEST_CASE("writer rejects records that do not match the header (model bugs)") {
    TempDir td;
    Writer w(td / "w.trace", sample_header());
    CHECK_THROWS_AS(w.write(0, 0, 0, {1, 2}), std::logic_error);            // too few
    CHECK_THROWS_AS(w.write(0, 0, 0, {1, 2, 3, 4}), std::logic_error);      // too many
    CHECK_THROWS_AS(w.write(0, 0, 0, {0x1000000, 0, 0}), std::logic_error); // u: 25 bits
    CHECK_THROWS_AS(w.write(0, 0, 0, {0, 0, 16}), std::logic_error);        // flags: 5 bits
    CHECK_THROWS_AS(w.write(0, 0, 1, {0x2000, 0, 0, 0}), std::logic_error); // lambda: 14 bits
    CHECK_THROWS_AS(w.write(0, 0, 2, {0}), std::logic_error);               // no stage 2
    CHECK_THROWS_AS(w.write(4, 0, 0, {0, 0, 0}), std::logic_error);         // x = width
    CHECK_THROWS_AS(w.write(0, -1, 0, {0, 0, 0}), std::logic_error);        // y < 0
    w.write(3, 2, 0, {0xffffff, 0, 15});
    CHECK(w.records() == 1);
    w.commit();
    CHECK_THROWS_AS(w.write(0, 0, 0, {0, 0, 0}), std::logic_error);
    CHECK_THROWS_AS(w.commit(), std::logic_error);
    CHECK(slurp(td / "w.trace").find("3 2 persp u=ffffff v=000000 flags=f\nend 1\n") !=
          std::string::npos);

    Header bad = sample_header();
    bad.stages[1].name = "persp";
    CHECK_THROWS_AS(Writer(td / "b.trace", bad), std::logic_error);
    bad = sample_header();
    bad.stages[0].fields[0].int_bits = 60; // 68 bits
    CHECK_THROWS_AS(Writer(td / "b.trace", bad), std::logic_error);
    bad = sample_header();
    bad.scene = "two\nlines";
    CHECK_THROWS_AS(Writer(td / "b.trace", bad), std::logic_error);
    bad = sample_header();
    bad.stages[0].fields[1].name = "u";
    CHECK_THROWS_AS(Writer(td / "b.trace", bad), std::logic_error);
    CHECK(td.files() == std::vector<std::string>{"w.trace"});
}

TEST_CASE("a writer destroyed without commit() leaves no file behind") {
    TempDir td;
    const std::string path = td / "t.trace";
    {
        Writer w(path, sample_header());
        w.write(0, 0, 0, {1, 2, 3});
        CHECK_FALSE(fs::exists(path)); // only the temporary exists while writing
        const auto f = td.files();
        REQUIRE(f.size() == 1);
        CHECK(f[0] == "t.trace.tmp." + std::to_string(::getpid()));
    }
    CHECK(td.files().empty());

    // An existing trace is left untouched by an abandoned rewrite.
    spit(path, "old\n");
    {
        Writer w(path, sample_header());
        w.write(0, 0, 0, {1, 2, 3});
    }
    CHECK(slurp(path) == "old\n");
    CHECK(td.files() == std::vector<std::string>{"t.trace"});
}

TEST_CASE("writer to an unwritable path throws InputError naming it") {
    const std::string path = "/nonexistent-texsim-dir/sub/t.trace";
    try {
        Writer w(path, sample_header());
        FAIL("no exception");
    } catch (const InputError& e) {
        const std::string m = e.what();
        CHECK(m.find(path) != std::string::npos);
        CHECK(m.find("No such file or directory") != std::string::npos);
    }
    TempDir td; // a directory is not a file
    CHECK_THROWS_AS(Writer(td.dir.string(), sample_header()), InputError);
}

TEST_CASE("writing to /dev/full is detected") {
    if (!fs::exists("/dev/full")) return;
    SUBCASE("at commit") {
        Writer w("/dev/full", sample_header());
        w.write(0, 0, 0, {1, 2, 3});
        try {
            w.commit();
            FAIL("no exception");
        } catch (const InputError& e) {
            const std::string m = e.what();
            CHECK(m.find("/dev/full") != std::string::npos);
            CHECK(m.find("No space left on device") != std::string::npos);
        }
        CHECK_THROWS_AS(w.write(0, 0, 0, {1, 2, 3}), InputError); // stays failed
    }
    SUBCASE("while streaming records") {
        Writer w("/dev/full", sample_header(1024, 1024));
        bool threw = false;
        try {
            for (int y = 0; y < 1024; ++y)
                for (int x = 0; x < 1024; ++x) w.write(x, y, 0, {0xffffff, 0xffffff, 15});
        } catch (const InputError&) {
            threw = true;
        }
        CHECK(threw);
        CHECK(w.records() < 1024 * 1024);
    }
    CHECK(fs::is_character_file("/dev/full"));
}

TEST_CASE("reader rejects each class of malformed input, naming the line and the problem") {
    REQUIRE(read_error(kGood).empty());
    struct Case {
        std::string text;
        int line;
        std::string problem;
    };
    const std::vector<Case> cases = {
        {"", 1, "empty file"},
        {edit(1, "texsim-trace"), 1, "bad magic"},
        {edit(1, "P6 640 480"), 1, "bad magic"},
        {edit(1, "texsim-trace 2"), 1, "unsupported trace format version '2'"},
        {edit(2, "model"), 2, "bad model version"},
        {edit(3, "config 89AB0123CDEF4567"), 3, "bad config hash"},
        {edit(3, "config 89ab0123"), 3, "bad config hash"},
        {edit(3, "<del>"), 3, "expected the 'config' line, got 'scene'"},
        {edit(5, "frame 0 2"), 5, "bad frame line"},
        {edit(5, "frame 2"), 5, "bad frame line"},
        {edit(5, "frame 2 x"), 5, "bad frame line"},
        {edit(7, "stage persp lambda:s5.8"), 7, "duplicate stage 'persp'"},
        {edit(7, "stage lod lambda:s5.8 lambda:u4.0"), 7, "duplicate field 'lambda'"},
        {edit(7, "stage lod"), 7, "declares no fields"},
        {edit(7, "stage lod lambda:x5.8 fine:u4.0 coarse:u4.0 gamma:u0.8"), 7, "bad format 'x5.8'"},
        {edit(7, "stage lod lambda:s5 fine:u4.0 coarse:u4.0 gamma:u0.8"), 7, "bad format 's5'"},
        {edit(7, "stage lod lambda:s60.8 fine:u4.0 coarse:u4.0 gamma:u0.8"), 7, "68 bits wide"},
        {edit(7, "stage lod lambda:s0.0 fine:u4.0 coarse:u4.0 gamma:u0.8"), 7, "0 bits wide"},
        {edit(7, "stage lod lambda fine:u4.0 coarse:u4.0 gamma:u0.8"), 7, "bad field declaration"},
        {edit(7, "stage 9lod lambda:s5.8"), 7, "bad stage name '9lod'"},
        {edit(8, "meta"), 8, "bad meta line"},
        {edit(8, "model 0.2.0"), 8, "duplicate 'model' line"},
        {edit(8, "colour blue"), 8, "unknown header line 'colour blue'"},
        {edit(9, "records now"), 9, "junk after 'records'"},
        {edit(10, "0 0 tex u=0001a2 v=fff000 flags=0"), 10, "unknown stage 'tex'"},
        {edit(10, "0 0 persp v=fff000 u=0001a2 flags=0"), 10, "field 'v' out of order"},
        {edit(10, "0 0 persp u=0001a2 v=fff000"), 10, "missing field 'flags'"},
        {edit(10, "0 0 persp u=0001a2 w=fff000 flags=0"), 10, "unknown field 'w'"},
        {edit(10, "0 0 persp u=0001a2 v=fff000 flags=0 x=1"), 10, "extra token 'x=1'"},
        {edit(10, "0 0 persp u=0001a2 v=fff000 flags"), 10, "bad field 'flags'"},
        {edit(11, "0 0 lod lambda=3fff fine=0 coarse=1 gamma=80"), 11, "too wide for s5.8"},
        {edit(11, "0 0 lod lambda=00f80 fine=0 coarse=1 gamma=80"), 11, "5 hex digits, expected 4"},
        {edit(11, "0 0 lod lambda=f80 fine=0 coarse=1 gamma=80"), 11, "3 hex digits, expected 4"},
        {edit(11, "0 0 lod lambda=0f8g fine=0 coarse=1 gamma=80"), 11, "non-hex digit"},
        {edit(11, "0 0 lod lambda=0F80 fine=0 coarse=1 gamma=80"), 11, "uppercase hex"},
        {edit(11, "0 0 lod lambda=-001 fine=0 coarse=1 gamma=80"), 11, "non-hex digit"},
        {edit(12, "2 0 persp u=0002a2 v=fff000 flags=1"), 12, "x coordinate '2' outside the frame"},
        {edit(12, "0 5 persp u=0002a2 v=fff000 flags=1"), 12, "y coordinate '5' outside the frame"},
        {edit(12, "-1 0 persp u=0002a2 v=fff000 flags=1"), 12, "expected a record"},
        {edit(12, "99999999999999999999 0 persp u=0 v=0 flags=1"), 12, "outside the frame"},
        {edit(12, "1  0 persp u=0002a2 v=fff000 flags=1"), 12, "double space"},
        {edit(12, "1 0 persp u=0002a2 v=fff000 flags=1 "), 12, "trailing"},
        {edit(12, ""), 12, "empty line"},
        {edit(12, "1 0 persp u=0002a2 v=fff000 flags=1\r"), 12, "carriage return"},
        {edit(12, "stage tex t:u8.0"), 12, "expected a record"},
        {edit(14, "<del>"), 14, "missing trailer 'end 4'"},
        {edit(14, "end 5"), 14, "record count mismatch: the trailer says 5, the trace has 4"},
        {edit(14, "end four"), 14, "bad trailer"},
        {kGood + "0 0 persp u=0001a2 v=fff000 flags=0\n", 15, "junk after the trailer"},
        {kGood + "\n", 15, "junk after the trailer"},
        {kGood.substr(0, kGood.size() - 1), 14, "no newline at end of file"},
        {edit(8, "meta seed 42\nmeta seed 43"), 9, "duplicate meta key 'seed'"},
        {edit(9, "<del>"), 9, "unknown header line '0 0 persp"},
        {edit(6, "records"), 6, "no stage declared"},
        {"texsim-trace 1\nmodel 0.1.0\n", 3, "unexpected end of file in the header"},
        {kGood.substr(0, kGood.find("v=fff000 flags=1")), 12, "no newline at end of file"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.text);
        const std::string e = read_error(c.text);
        CHECK_MESSAGE(e.find("t.trace:" + std::to_string(c.line) + ": ") == 0, e);
        CHECK_MESSAGE(e.find(c.problem) != std::string::npos, e);
    }
}

TEST_CASE("an over-long line is rejected without reading it all into memory") {
    const std::string text = "texsim-trace 1\nmodel " + std::string(kMaxLineLength + 10, 'x');
    const std::string e = read_error(text);
    CHECK(e.find("t.trace:2: line longer than") == 0);
}

TEST_CASE("reader keeps failing after an error and can be driven from a file path") {
    std::istringstream in(edit(12, "1 0 persp u=zz"));
    Reader r(in, "t.trace");
    Record rec;
    CHECK(r.next(rec));
    CHECK(r.line() == 10);
    CHECK(r.next(rec));
    CHECK_THROWS_WITH_AS(r.next(rec), doctest::Contains("t.trace:12:"), InputError);
    CHECK_THROWS_WITH_AS(r.next(rec), doctest::Contains("t.trace:12:"), InputError);
    CHECK_THROWS_WITH_AS(Reader("/nonexistent/x.trace"),
                         doctest::Contains("/nonexistent/x.trace: cannot open"), InputError);
}

TEST_CASE("every proper prefix of a trace is rejected as truncated") {
    for (std::size_t n = 0; n < kGood.size(); ++n) {
        CAPTURE(n);
        CHECK_FALSE(read_error(kGood.substr(0, n)).empty());
    }
}

TEST_CASE("random corruption gives a valid trace or an InputError, nothing else") {
    std::mt19937 rng(12345);
    const std::string bytes = "0123456789abcdefABCDEF =:.-\n\r\t\x01\xff sxyzu";
    int rejected = 0;
    for (int iter = 0; iter < 3000; ++iter) {
        std::string t = kGood;
        const int edits = 1 + static_cast<int>(rng() % 4);
        for (int k = 0; k < edits; ++k) {
            const std::size_t p = rng() % t.size();
            switch (rng() % 3) {
            case 0:
                t[p] = bytes[rng() % bytes.size()];
                break;
            case 1:
                t.erase(p, 1 + rng() % 8);
                break;
            default:
                t.insert(p, 1, bytes[rng() % bytes.size()]);
                break;
            }
            if (t.empty()) t = "x";
        }
        std::istringstream in(t);
        try {
            validate(in, "f.trace");
        } catch (const InputError& e) {
            CHECK(std::string(e.what()).rfind("f.trace:", 0) == 0);
            ++rejected;
        }
    }
    CHECK(rejected > 2000);
}

TEST_CASE("diff: identical traces are equal, header-only changes are notes") {
    TempDir td;
    write_sample(td / "a.trace", sample_header());
    write_sample(td / "b.trace", sample_header());
    auto r = run_diff(td / "a.trace", td / "b.trace");
    CHECK(r.rc == 0);
    CHECK(r.err.empty());
    CHECK(r.out.find("note:") == std::string::npos);
    CHECK(r.out.size() > 13);
    CHECK(r.out.substr(r.out.size() - 13) == "traces equal\n");

    Header h2 = sample_header();
    h2.model_version = "0.2.0";
    h2.config_hash = 1;
    h2.scene = "other.json";
    h2.meta = {{"threads", "2"}, {"host", "ci"}};
    write_sample(td / "c.trace", h2);
    r = run_diff(td / "a.trace", td / "c.trace");
    CHECK(r.rc == 0);
    CHECK(r.out.find("note: model version differs: A=0.1.0 B=0.2.0") != std::string::npos);
    CHECK(r.out.find("note: config hash differs: A=89ab0123cdef4567 B=0000000000000001") !=
          std::string::npos);
    CHECK(r.out.find("note: scene differs") != std::string::npos);
    CHECK(r.out.find("note: meta threads differs: A='1' B='2'") != std::string::npos);
    CHECK(r.out.find("note: meta compiler only in A: 'g++ 12 -O2'") != std::string::npos);
    CHECK(r.out.find("note: meta host only in B: 'ci'") != std::string::npos);
    CHECK(r.out.find("traces equal\n") != std::string::npos);
}

TEST_CASE("diff: one bit in one field of one stage of one pixel is caught and named") {
    TempDir td;
    write_sample(td / "a.trace", sample_header());
    write_sample(td / "b.trace", sample_header(), 2, 1);
    const auto r = run_diff(td / "a.trace", td / "b.trace");
    CHECK(r.rc == 1);
    CHECK(r.err.empty());
    // lambda at x = 2 is 15.5 - 0.5 = 15.0 = 0x0f00; B has its LSB flipped. Record lines:
    // 10 header lines, pixel (2, 1) is pixel 6, its lod record is on line 10 + 2*6 + 2 = 24.
    CHECK(r.out.find("pixel (2, 1) stage lod field lambda: A=0x0f00 (= 15) B=0x0f01 "
                     "(= 15.00390625), B-A = +1 LSB [A:24 B:24]\n") != std::string::npos);
    CHECK(count_of(r.out, "pixel (") == 1);
    CHECK(r.out.find("  persp                  12             0\n") != std::string::npos);
    CHECK(r.out.find("  lod                    12             1\n") != std::string::npos);
    CHECK(r.out.find("    lambda                              1\n") != std::string::npos);
    CHECK(r.out.find("    gamma                               0\n") != std::string::npos);
    CHECK(r.out.substr(r.out.rfind("traces")) == "traces differ: 1 records in 1 stages\n");
}

TEST_CASE("diff: divergences are listed up to max_reported, then summarised") {
    TempDir td;
    Header hb = sample_header();
    write_sample(td / "a.trace", sample_header());
    { // B: every persp.flags differs, lambda at the last pixel is negative.
        Writer w(td / "b.trace", hb);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) {
                const FieldSpec& u = hb.stages[0].fields[0];
                w.write(
                    x, y, 0,
                    {u.pack(x * 256 + 0xa2), u.pack(-16 * 256 + y), std::uint64_t((x + 1) & 15)});
                const std::uint64_t l = x == 3 && y == 2
                                            ? 0x1f80
                                            : hb.stages[1].fields[0].pack(15 * 256 + 128 - 64 * x);
                w.write(x, y, 1, {l, 0, 1, std::uint64_t(0x80 + x)});
            }
        w.commit();
    }
    DiffOptions opt;
    opt.max_reported = 3;
    const auto r = run_diff(td / "a.trace", td / "b.trace", opt);
    CHECK(r.rc == 1);
    CHECK(count_of(r.out, "pixel (") == 3);
    CHECK(r.out.find("pixel (0, 0) stage persp field flags: A=0x0 (= 0) B=0x1 (= 1), B-A = +1 "
                     "LSB") != std::string::npos);
    CHECK(r.out.find("... 10 more divergences not listed (max_reported = 3)") != std::string::npos);
    CHECK(r.out.find("  persp                  12            12\n") != std::string::npos);
    CHECK(r.out.find("    flags                              12\n") != std::string::npos);
    CHECK(r.out.find("traces differ: 13 records in 2 stages\n") != std::string::npos);

    opt.max_reported = 100;
    const auto all = run_diff(td / "a.trace", td / "b.trace", opt);
    CHECK(count_of(all.out, "pixel (") == 13);
    CHECK(all.out.find("pixel (3, 2) stage lod field lambda: A=0x0ec0 (= 14.75) B=0x1f80 "
                       "(= -0.5), B-A = -3904 LSB") != std::string::npos);
}

TEST_CASE("diff: frame size and stage layout mismatches are differences") {
    TempDir td;
    write_sample(td / "a.trace", sample_header());
    write_sample(td / "f.trace", sample_header(3, 3));
    auto r = run_diff(td / "a.trace", td / "f.trace");
    CHECK(r.rc == 1);
    CHECK(r.out.find("difference: frame size differs: A=4x3 B=3x3") != std::string::npos);
    CHECK(r.out.find("difference: traces out of step at record 7: A has pixel (3, 0) stage persp "
                     "[A:17], B has pixel (0, 1) stage persp [B:17]; comparison stopped") !=
          std::string::npos);

    // B has an extra field in lod and an extra stage: the common fields are still compared.
    Header hb = sample_header();
    hb.stages[1].fields.push_back({"aniso", 4, 0, false});
    hb.stages.push_back({"tex", {{"r", 8, 0, false}}});
    {
        Writer w(td / "b.trace", hb);
        const FieldSpec& u = hb.stages[0].fields[0];
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) {
                w.write(x, y, 0, {u.pack(x * 256 + 0xa2), u.pack(-16 * 256 + y), std::uint64_t(x)});
                w.write(x, y, 1,
                        {hb.stages[1].fields[0].pack(15 * 256 + 128 - 64 * x), 0, 1,
                         std::uint64_t(0x80 + x + (x == 1 && y == 1)), 3});
                w.write(x, y, 2, {0x42});
            }
        w.commit();
    }
    r = run_diff(td / "a.trace", td / "b.trace");
    CHECK(r.rc == 1);
    CHECK(r.out.find("difference: stage lod field aniso only in B") != std::string::npos);
    CHECK(r.out.find("difference: stage tex only in B (its records are not compared)") !=
          std::string::npos);
    CHECK(r.out.find("pixel (1, 1) stage lod field gamma: A=0x81 (= 0.50390625) B=0x82 "
                     "(= 0.5078125)") != std::string::npos);
    CHECK(r.out.find("  tex          (only in B: 12 records not compared)") != std::string::npos);
    CHECK(r.out.find("traces differ: 1 records in 1 stages; stage layout differs\n") !=
          std::string::npos);
}

TEST_CASE("diff: a trace with fewer records (but a valid trailer) differs") {
    TempDir td;
    write_sample(td / "a.trace", sample_header());
    std::string b = slurp(td / "a.trace");
    const std::size_t cut = b.find("3 2 persp");
    b = b.substr(0, cut) + "end 22\n";
    spit(td / "b.trace", b);
    const auto r = run_diff(td / "a.trace", td / "b.trace");
    CHECK(r.rc == 1);
    CHECK(r.out.find("difference: A has 2 more records after the end of B (first: pixel (3, 2) "
                     "stage persp [A:33])") != std::string::npos);
    CHECK(r.out.find("traces differ: 0 records in 0 stages; A has 2 extra records") !=
          std::string::npos);
}

TEST_CASE("diff: truncated or malformed traces are errors (exit 2) naming file and line") {
    TempDir td;
    write_sample(td / "a.trace", sample_header());
    const std::string good = slurp(td / "a.trace");
    struct Case {
        std::string name, text, where;
    };
    const std::string mid = good.substr(0, good.find("2 1 lod") + 12); // cut mid-record
    const std::string no_trailer = good.substr(0, good.find("end 24"));
    std::string mismatch = good;
    mismatch.replace(mismatch.find("end 24"), 6, "end 25");
    const std::vector<Case> cases = {
        {"mid.trace", mid, ":24: incomplete last line"},
        {"notrailer.trace", no_trailer, ":35: unexpected end of file: missing trailer"},
        {"count.trace", mismatch, ":35: record count mismatch"},
    };
    for (const Case& c : cases) {
        spit(td / c.name, c.text);
        for (const bool as_b : {true, false}) {
            const auto r = as_b ? run_diff(td / "a.trace", td / c.name)
                                : run_diff(td / c.name, td / "a.trace");
            CAPTURE(r.out);
            CHECK(r.rc == 2);
            CHECK_MESSAGE(r.err.find(td / c.name + c.where) != std::string::npos, r.err);
        }
    }
    const auto r = run_diff(td / "a.trace", td / "missing.trace");
    CHECK(r.rc == 2);
    CHECK(r.err.find(td / "missing.trace" + ": cannot open the trace") != std::string::npos);

    std::istringstream a(kGood), b(edit(11, "0 0 lod lambda=0f80"));
    std::ostringstream out, err;
    CHECK(diff_streams(a, "a", b, "b", out, err) == 2);
    CHECK(err.str() == "texsim diff: b:11: stage 'lod' record is missing field 'fine'\n");
}
