// Exhaustive tests of texsim::Fixed (include/texsim/fixed.hpp) over every format of at most
// 8 bits: W in 1..8, I in −1..W+1, signed and unsigned (120 formats), each with all six
// quantisation × overflow modes.
//
// The expected values come from exact rational arithmetic written here, independently of
// fixed.hpp: a value is the rational raw · 2^-(W−I); Trunc is floor(x), RoundHalfUp is
// floor(x + 1/2), RoundHalfEven takes the nearer neighbour and the even one on a tie; Wrap is
// the mathematical residue modulo 2^W brought into [lo, lo + 2^W), Saturate a clamp to
// [lo, hi]. Nothing from texsim::detail is used to compute an expectation.
//
// What is covered:
// - each format against itself, every (a, b): a+b, a−b, a×b exactly and in the result format of
//   the ac_fixed rules, each converted back into the format with all six modes; the six
//   relational operators and <=>; −a;
// - every unordered pair of distinct formats of at most 4 bits (946 pairs), every (a, b): a+b,
//   a−b, a×b exactly, <=> and ==, and one direct conversion (b into A or a into B) whose
//   direction and mode rotate over the pairs;
// - every format with every mode: from_raw, from_int, from_double (exact points, ties,
//   near-ties, out of range, huge, tiny, non-finite), to_double, bits, lowest/highest/lsb,
//   format_name, shift_left/shift_right (n = 0..W+3 and far beyond), keep_frac, leading_zeros,
//   shl<N>/shr<N>.
//
// Every operation instantiated on a format costs the compiler a few milliseconds (fixed.hpp is
// inlined and optimised each time), which is what bounds the sweep: the templates here only run
// fixed.hpp on raws and hand back raws, one thin function per format or pair of formats, and
// all the checking is ordinary code. Every mismatch is counted, the first few are printed with
// their inputs, and each test case requires the count to be zero.

#include <texsim/fixed.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

using texsim::Fixed;
using texsim::Overflow;
using texsim::Quant;
using texsim::Sign;
using i64 = std::int64_t;
using u64 = std::uint64_t;

// ---------------------------------------------------------------------------------------------
// Exact rationals with int64 numerator and denominator. Every operation checks for overflow and
// throws rather than produce a wrong expectation.

i64 mul_checked(i64 a, i64 b) {
    i64 r = 0;
    if (__builtin_mul_overflow(a, b, &r)) throw std::overflow_error("Rational: int64 overflow");
    return r;
}
i64 add_checked(i64 a, i64 b) {
    i64 r = 0;
    if (__builtin_add_overflow(a, b, &r)) throw std::overflow_error("Rational: int64 overflow");
    return r;
}

struct Rational {
    i64 num = 0;
    i64 den = 1; // > 0, gcd(num, den) == 1

    Rational() = default;
    Rational(i64 n) : num(n) {} // NOLINT: integers are rationals
    Rational(i64 n, i64 d) {
        if (d == 0) throw std::domain_error("Rational: zero denominator");
        if (d < 0) n = -n, d = -d;
        const i64 g = std::gcd(n, d);
        num = n / g;
        den = d / g;
    }
};

Rational operator+(const Rational& a, const Rational& b) {
    return {add_checked(mul_checked(a.num, b.den), mul_checked(b.num, a.den)),
            mul_checked(a.den, b.den)};
}
Rational operator-(const Rational& a) {
    return {-a.num, a.den};
}
Rational operator-(const Rational& a, const Rational& b) {
    return a + (-b);
}
Rational operator*(const Rational& a, const Rational& b) {
    return {mul_checked(a.num, b.num), mul_checked(a.den, b.den)};
}
bool operator==(const Rational& a, const Rational& b) {
    return a.num == b.num && a.den == b.den;
}
std::strong_ordering operator<=>(const Rational& a, const Rational& b) {
    return mul_checked(a.num, b.den) <=> mul_checked(b.num, a.den);
}

// 2^e as a rational, |e| ≤ 62.
Rational pow2(int e) {
    if (e > 62 || e < -62) throw std::overflow_error("Rational: 2^e out of range");
    return e >= 0 ? Rational(i64(1) << e) : Rational(1, i64(1) << -e);
}

// The largest integer ≤ x.
i64 floor_of(const Rational& x) {
    i64 q = x.num / x.den; // truncates toward zero
    if (x.num % x.den != 0 && x.num < 0) --q;
    return q;
}

// x as a double; exact for the dyadic rationals used here (|num| < 2^53, den a power of two).
double to_double(const Rational& x) {
    if (std::abs(x.num) >= (i64(1) << 53) || (x.den & (x.den - 1)) != 0)
        throw std::logic_error("Rational: not exactly a double");
    return static_cast<double>(x.num) / static_cast<double>(x.den);
}

std::string str(const Rational& x) {
    return x.den == 1 ? std::to_string(x.num) : std::to_string(x.num) + "/" + std::to_string(x.den);
}

// ---------------------------------------------------------------------------------------------
// Formats, modes and the reference conversion.

struct Format {
    int w = 1;     // total bits
    int i = 0;     // integer bits
    bool s = true; // signed

    constexpr int frac() const { return w - i; }
    constexpr i64 lo() const { return s ? -(i64(1) << (w - 1)) : 0; }
    constexpr i64 hi() const { return s ? (i64(1) << (w - 1)) - 1 : (i64(1) << w) - 1; }
    constexpr bool operator==(const Format&) const = default;
};

std::string str(const Format& f) {
    // Appended piece by piece: GCC 12 at -O3 warns (-Wrestrict, a false positive) about
    // const char* + std::string&&.
    std::string s = f.s ? "s" : "u";
    s += std::to_string(f.i);
    s += '.';
    s += std::to_string(f.frac());
    return s;
}

template <typename X>
constexpr Format format_of() {
    return {X::width, X::int_bits, X::is_signed};
}

// The value raw · 2^-(W−I).
Rational value(i64 raw, const Format& f) {
    return Rational(raw) * pow2(-f.frac());
}

struct Mode {
    Quant q;
    Overflow o;
};
// The order of the six modes in every array below.
constexpr std::array<Mode, 6> kModes{{{Quant::Trunc, Overflow::Wrap},
                                      {Quant::Trunc, Overflow::Saturate},
                                      {Quant::RoundHalfUp, Overflow::Wrap},
                                      {Quant::RoundHalfUp, Overflow::Saturate},
                                      {Quant::RoundHalfEven, Overflow::Wrap},
                                      {Quant::RoundHalfEven, Overflow::Saturate}}};

std::string str(const Mode& m) {
    return std::string(texsim::to_string(m.q)) + "/" + texsim::to_string(m.o);
}

const Rational kHalf{1, 2};

// Rounds x (in units of the destination LSB) to an integer.
i64 quantise(const Rational& x, Quant q) {
    switch (q) {
    case Quant::Trunc:
        return floor_of(x);
    case Quant::RoundHalfUp:
        return floor_of(x + kHalf);
    case Quant::RoundHalfEven: {
        const i64 below = floor_of(x);
        const Rational above_by = x - Rational(below); // in [0, 1)
        if (above_by < kHalf) return below;
        if (above_by > kHalf) return below + 1;
        return below % 2 == 0 ? below : below + 1;
    }
    }
    throw std::logic_error("unknown Quant");
}

// Brings an integer raw r into f's range.
i64 overflow(i64 r, const Format& f, Overflow o) {
    if (o == Overflow::Saturate) return r < f.lo() ? f.lo() : r > f.hi() ? f.hi() : r;
    const i64 m = i64(1) << f.w; // the residue of r − lo modulo 2^W, shifted back by lo
    return ((r - f.lo()) % m + m) % m + f.lo();
}

// overflow(r · 2^k) for k ≥ 0 that may exceed int64: once k ≥ W the residue is 0.
i64 overflow_scaled(i64 r, int k, const Format& f, Overflow o) {
    if (k <= 40) return overflow(r * (i64(1) << k), f, o);
    if (r == 0) return 0;
    if (o == Overflow::Wrap) return 0;
    return r < 0 ? f.lo() : f.hi();
}

// The raw that converting the exact value v into format f with mode m must give.
i64 expect_convert(const Rational& v, const Format& f, const Mode& m) {
    return overflow(quantise(v * pow2(f.frac()), m.q), f, m.o);
}

// Whether v lies on f's grid and within its range.
bool representable(const Rational& v, const Format& f) {
    const Rational scaled = v * pow2(f.frac());
    return scaled.den == 1 && scaled.num >= f.lo() && scaled.num <= f.hi();
}

// The result formats of + − × (as ac_fixed), written from the rules.
Format sum_format(const Format& a, const Format& b) {
    const int i = std::max(a.i + (b.s && !a.s), b.i + (a.s && !b.s)) + 1;
    const int f = std::max(a.frac(), b.frac());
    return {i + f, i, a.s || b.s};
}
Format diff_format(const Format& a, const Format& b) {
    Format r = sum_format(a, b);
    r.s = true;
    return r;
}
Format prod_format(const Format& a, const Format& b) {
    return {a.w + b.w, a.i + b.i, a.s || b.s};
}

// ---------------------------------------------------------------------------------------------
// Mismatch bookkeeping.

struct Tally {
    u64 cases = 0; // operand pairs, for the pair sweeps
    u64 checks = 0;
    u64 failures = 0;
    std::vector<std::string> first;

    template <typename Describe>
    void check(bool ok, Describe&& describe) {
        ++checks;
        if (ok) return;
        ++failures;
        if (first.size() < 12) first.push_back(describe());
    }
    // Reports the first mismatches and requires that there were none.
    void finish() {
        for (const std::string& m : first) MESSAGE(m);
        if (cases != 0) CHECK(cases > 0); // with --success, these show how much ran
        CHECK(checks > 0);
        REQUIRE(failures == 0);
    }
};

std::string raw_str(const Format& f, i64 raw) {
    return str(f) + " raw " + std::to_string(raw);
}

// ---------------------------------------------------------------------------------------------
// Type lists of formats.

template <typename... Ts>
struct TypeList {};

template <typename... A, typename... B>
constexpr TypeList<A..., B...> operator+(TypeList<A...>, TypeList<B...>) {
    return {};
}

template <int W, Sign S, int... K>
constexpr TypeList<Fixed<W, K - 1, S>...> width_formats(std::integer_sequence<int, K...>) {
    return {};
}
// Every format of width W and signedness S: I in −1..W+1.
template <int W, Sign S>
using FormatsOf = decltype(width_formats<W, S>(std::make_integer_sequence<int, W + 3>{}));

template <int W>
using BothSigns = decltype(FormatsOf<W, Sign::Signed>{} + FormatsOf<W, Sign::Unsigned>{});

using UpTo4 = decltype(BothSigns<1>{} + BothSigns<2>{} + BothSigns<3>{} + BothSigns<4>{});
using UpTo8 = decltype(UpTo4{} + BothSigns<5>{} + BothSigns<6>{} + BothSigns<7>{} + BothSigns<8>{});

template <typename List>
struct Types;
template <typename... Ts>
struct Types<TypeList<Ts...>> {
    static constexpr std::size_t size = sizeof...(Ts);
    template <std::size_t K>
    using at = std::tuple_element_t<K, std::tuple<Ts...>>;
};

// ---------------------------------------------------------------------------------------------
// The thin instantiated part: run an operation of fixed.hpp on raws, hand back raws.

template <typename X>
constexpr i64 raw_of(const X& x) {
    return static_cast<i64>(x.raw());
}

// Every value of format X, in raw order: a table built at compile time.
template <typename X>
constexpr auto make_operands() {
    constexpr Format f = format_of<X>();
    std::array<X, std::size_t(f.hi() - f.lo() + 1)> v{};
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = X::from_raw(f.lo() + i64(k));
    return v;
}
template <typename X>
constexpr auto kOperands = make_operands<X>();

template <typename X>
const X& operand(i64 raw) {
    return kOperands<X>[std::size_t(raw - format_of<X>().lo())];
}

// x converted into Fixed<W, I, S> with the mode kModes[M].
template <int W, int I, Sign S, std::size_t M, typename X>
i64 convert_with(const X& x) {
    return raw_of(Fixed<W, I, S, kModes[M].q, kModes[M].o>(x));
}

// Bits of PairResult::cmp.
constexpr unsigned kLt = 1, kLe = 2, kGt = 4, kGe = 8, kEq = 16, kNe = 32;

template <typename X, typename Y>
unsigned compare_bits(const X& x, const Y& y) {
    return (x < y ? kLt : 0u) | (x <= y ? kLe : 0u) | (x > y ? kGt : 0u) | (x >= y ? kGe : 0u) |
           (x == y ? kEq : 0u) | (x != y ? kNe : 0u);
}
template <typename X, typename Y>
int spaceship_sign(const X& x, const Y& y) {
    const std::strong_ordering c = x <=> y;
    return c < 0 ? -1 : c > 0 ? 1 : 0;
}

// What one (a, b) gives. The three results are a+b, a−b, a×b.
struct PairResult {
    std::array<Format, 3> f;
    std::array<i64, 3> raw{};
    i64 to_a[3][6] = {};            // same-format pairs: each result into A with each mode
    i64 converted = 0;              // mixed pairs: b into A or a into B (PairOps::into_a, mode)
    unsigned cmp = 0, cmp_mask = 0; // compare_bits(a, b), restricted to the bits tested
    int spaceship = 0;              // sign of a <=> b
};

template <typename A, typename B>
void run_ops(const A& a, const B& b, PairResult& r) {
    const auto sum = a + b;
    const auto diff = a - b;
    const auto prod = a * b;
    r.f = {format_of<decltype(sum)>(), format_of<decltype(diff)>(), format_of<decltype(prod)>()};
    r.raw = {raw_of(sum), raw_of(diff), raw_of(prod)};
    r.spaceship = spaceship_sign(a, b);
}

// A against itself: the results are also converted back into A with every mode.
template <typename A>
void run_same(std::size_t ia, std::size_t ib, PairResult& r) {
    const A& a = kOperands<A>[ia];
    const A& b = kOperands<A>[ib];
    run_ops(a, b, r);
    constexpr int W = A::width, I = A::int_bits;
    constexpr Sign S = A::sign;
    const auto sum = a + b;
    const auto diff = a - b;
    const auto prod = a * b;
    r.cmp = compare_bits(a, b); // (b, a) is another pair
    r.cmp_mask = kLt | kLe | kGt | kGe | kEq | kNe;
    [&]<std::size_t... M>(std::index_sequence<M...>) {
        ((r.to_a[0][M] = convert_with<W, I, S, M>(sum)), ...);
        ((r.to_a[1][M] = convert_with<W, I, S, M>(diff)), ...);
        ((r.to_a[2][M] = convert_with<W, I, S, M>(prod)), ...);
    }
    (std::make_index_sequence<6>{});
}

// A against B ≠ A, for one of the two orders of each unordered pair. To bound compile time, a
// mixed pair gets one direct conversion (b into A or a into B, with a mode, both rotating over
// the pairs) and the comparisons <=> and == (the same-format sweeps test all six relational
// operators; the conversions of full-precision results, every mode).
template <typename A, typename B, bool IntoA, std::size_t M>
void run_mixed(std::size_t ia, std::size_t ib, PairResult& r) {
    const A& a = kOperands<A>[ia];
    const B& b = kOperands<B>[ib];
    run_ops(a, b, r);
    if constexpr (IntoA)
        r.converted = convert_with<A::width, A::int_bits, A::sign, M>(b);
    else
        r.converted = convert_with<B::width, B::int_bits, B::sign, M>(a);
    r.cmp = a == b ? kEq : 0u;
    r.cmp_mask = kEq;
}

// One entry of a table of format pairs; run is null for an unused entry.
struct PairOps {
    Format a, b;
    bool same = false;    // b's format is a's: to_a is filled, converted is not
    bool into_a = false;  // mixed: converted is b into A (else a into B)
    std::size_t mode = 0; // mixed: with kModes[mode]
    void (*run)(std::size_t, std::size_t, PairResult&) = nullptr;
};

// The one-operand operations of one format with one mode. The raw arguments must be in the
// format's range except for from_raw's. Operations that do not depend on the mode are only set
// for (Trunc, Wrap), those that depend on the overflow mode only for Trunc; the others are null.
struct FormatOps {
    Format f;
    Mode m{};
    i64 (*from_double)(double) = nullptr;
    i64 (*from_int)(i64) = nullptr;
    i64 (*shift_left)(i64, int) = nullptr;
    i64 (*shift_right)(i64, int) = nullptr;
    i64 (*keep_frac)(i64, int) = nullptr;
    // Overflow-mode dependent.
    i64 (*from_raw)(i64) = nullptr;
    std::array<i64, 3> lowest_highest_lsb{};
    // Mode independent.
    double (*to_double)(i64) = nullptr;
    u64 (*bits)(i64) = nullptr;
    int (*leading_zeros)(i64) = nullptr; // unsigned formats only
    i64 (*negate)(i64) = nullptr;        // -x
    Format negate_f;
    std::string (*name)() = nullptr; // format_name<X>
};

template <typename X>
constexpr FormatOps format_ops() {
    FormatOps o;
    o.f = format_of<X>();
    o.m = {X::quant, X::overflow};
    o.from_double = [](double x) { return raw_of(X::from_double(x)); };
    o.keep_frac = [](i64 r, int n) { return raw_of(operand<X>(r).keep_frac(n)); };
    // Each instantiation costs compile time. Past 4 bits, shift_left and from_int are tested
    // with Trunc only (shift_left never drops bits; from_int drops bits only when I > W, which
    // the formats of up to 4 bits cover with every mode) and shift_right with Wrap only (it
    // cannot overflow).
    constexpr bool small = X::width <= 4;
    if constexpr (small || X::quant == Quant::Trunc) {
        o.from_int = [](i64 v) { return raw_of(X::from_int(v)); };
        o.shift_left = [](i64 r, int n) { return raw_of(operand<X>(r).shift_left(n)); };
    }
    if constexpr (small || X::overflow == Overflow::Wrap)
        o.shift_right = [](i64 r, int n) { return raw_of(operand<X>(r).shift_right(n)); };
    if constexpr (X::quant == Quant::Trunc) {
        o.from_raw = [](i64 r) { return raw_of(X::from_raw(r)); };
        o.lowest_highest_lsb = {raw_of(X::lowest()), raw_of(X::highest()), raw_of(X::lsb())};
    }
    if constexpr (X::quant == Quant::Trunc && X::overflow == Overflow::Wrap) {
        o.to_double = [](i64 r) { return operand<X>(r).to_double(); };
        o.bits = [](i64 r) { return static_cast<u64>(operand<X>(r).bits()); };
        if constexpr (!X::is_signed)
            o.leading_zeros = [](i64 r) { return operand<X>(r).leading_zeros(); };
        o.negate = [](i64 r) { return raw_of(-operand<X>(r)); };
        o.negate_f = format_of<decltype(-X{})>();
        o.name = &texsim::format_name<X>;
    }
    return o;
}

template <typename List, std::size_t... Q>
constexpr std::array<FormatOps, sizeof...(Q)> format_ops_table(std::index_sequence<Q...>) {
    using T = Types<List>;
    return {format_ops<Fixed<T::template at<Q / 6>::width, T::template at<Q / 6>::int_bits,
                             T::template at<Q / 6>::sign, kModes[Q % 6].q, kModes[Q % 6].o>>()...};
}
// Every mode of every format of at most 8 bits.
constexpr auto kFormatOps =
    format_ops_table<UpTo8>(std::make_index_sequence<6 * Types<UpTo8>::size>{});

// shl<N> and shr<N>: the result's format and raw.
struct ShiftResult {
    Format f;
    i64 raw;
    bool default_modes; // the result has Trunc and Wrap
};
template <typename X>
ShiftResult shift_result(const X& x) {
    return {format_of<X>(), raw_of(x), X::quant == Quant::Trunc && X::overflow == Overflow::Wrap};
}
struct CompileTimeShifts {
    Format f;
    std::array<int, 2> n;
    std::array<ShiftResult, 2> (*shl)(i64);
    std::array<ShiftResult, 2> (*shr)(i64);
};
template <typename X>
constexpr CompileTimeShifts compile_time_shifts() {
    return {format_of<X>(),
            {-2, 11},
            [](i64 r) {
                const X& x = operand<X>(r);
                return std::array<ShiftResult, 2>{shift_result(x.template shl<-2>()),
                                                  shift_result(x.template shl<11>())};
            },
            [](i64 r) {
                const X& x = operand<X>(r);
                return std::array<ShiftResult, 2>{shift_result(x.template shr<-2>()),
                                                  shift_result(x.template shr<11>())};
            }};
}

// ---------------------------------------------------------------------------------------------
// The checks: ordinary code.

// The six conversions of the exact value v into f, in kModes order.
std::array<i64, 6> expect_all_modes(const Rational& v, const Format& f) {
    std::array<i64, 6> e{};
    for (std::size_t k = 0; k < kModes.size(); ++k) e[k] = expect_convert(v, f, kModes[k]);
    return e;
}

void check_result_format(Tally& t, const PairOps& p, const char* op, const Format& got,
                         const Format& want) {
    t.check(got == want, [&] {
        return "a " + str(p.a) + ", b " + str(p.b) + ": " + op + " has format " + str(got) +
               ", want " + str(want);
    });
}

unsigned expect_compare_bits(const Rational& x, const Rational& y) {
    return (x < y ? kLt : 0u) | (x <= y ? kLe : 0u) | (x > y ? kGt : 0u) | (x >= y ? kGe : 0u) |
           (x == y ? kEq : 0u) | (x != y ? kNe : 0u);
}

// All (a, b) of formats p.a × p.b: a+b, a−b, a×b exactly, the conversions and comparisons.
void check_pair(Tally& t, const PairOps& p) {
    const Format fa = p.a, fb = p.b;
    const char* const op[3] = {"a+b", "a-b", "a*b"};
    PairResult r;
    p.run(0, 0, r);
    check_result_format(t, p, op[0], r.f[0], sum_format(fa, fb));
    check_result_format(t, p, op[1], r.f[1], diff_format(fa, fb));
    check_result_format(t, p, op[2], r.f[2], prod_format(fa, fb));

    for (i64 ra = fa.lo(); ra <= fa.hi(); ++ra) {
        const Rational va = value(ra, fa);
        for (i64 rb = fb.lo(); rb <= fb.hi(); ++rb) {
            const Rational vb = value(rb, fb);
            p.run(std::size_t(ra - fa.lo()), std::size_t(rb - fb.lo()), r);
            ++t.cases;
            auto ctx = [&] { return "a = " + raw_str(fa, ra) + ", b = " + raw_str(fb, rb) + ": "; };

            const Rational exact[3] = {va + vb, va - vb, va * vb};
            for (int k = 0; k < 3; ++k) {
                const Rational v = value(r.raw[k], r.f[k]);
                t.check(v == exact[k] && representable(exact[k], r.f[k]), [&] {
                    return ctx() + op[k] + " = " + str(v) + " (raw " + std::to_string(r.raw[k]) +
                           " of " + str(r.f[k]) + "), exact " + str(exact[k]);
                });
                if (!p.same) continue;
                const std::array<i64, 6> want = expect_all_modes(exact[k], fa);
                for (std::size_t m = 0; m < 6; ++m) {
                    t.check(r.to_a[k][m] == want[m], [&] {
                        return ctx() + op[k] + " = " + str(exact[k]) + " into " + str(fa) + " " +
                               str(kModes[m]) + ": raw " + std::to_string(r.to_a[k][m]) +
                               ", want " + std::to_string(want[m]);
                    });
                }
            }
            if (!p.same) {
                const Format to = p.into_a ? fa : fb;
                const Rational& v = p.into_a ? vb : va;
                const i64 want = expect_convert(v, to, kModes[p.mode]);
                t.check(r.converted == want, [&] {
                    return ctx() + (p.into_a ? "b" : "a") + " into " + str(to) + " " +
                           str(kModes[p.mode]) + ": raw " + std::to_string(r.converted) +
                           ", want " + std::to_string(want);
                });
            }
            const unsigned want_cmp = expect_compare_bits(va, vb) & r.cmp_mask;
            const int want_ss = va < vb ? -1 : va > vb ? 1 : 0;
            t.check(r.cmp == want_cmp && r.spaceship == want_ss, [&] {
                return ctx() + "comparisons of " + str(va) + " and " + str(vb) + ": bits " +
                       std::to_string(r.cmp) + " (want " + std::to_string(want_cmp) + "), <=> " +
                       std::to_string(r.spaceship);
            });
        }
    }
}

template <typename... As>
constexpr std::array<PairOps, sizeof...(As)> same_format_pairs(TypeList<As...>) {
    return {PairOps{format_of<As>(), format_of<As>(), true, false, 0, &run_same<As>}...};
}

template <typename List, std::size_t Q>
constexpr PairOps mixed_entry() {
    using T = Types<List>;
    constexpr std::size_t i = Q / T::size, j = Q % T::size;
    if constexpr (i < j) {
        using A = typename T::template at<i>;
        using B = typename T::template at<j>;
        constexpr bool into_a = (i + j) % 2 == 0;
        constexpr std::size_t m = Q % 6;
        return {format_of<A>(), format_of<B>(), false, into_a, m, &run_mixed<A, B, into_a, m>};
    } else {
        return {};
    }
}
// Every unordered pair {A, B} of distinct formats in List, once (other entries are unused).
template <typename List, std::size_t... Q>
constexpr std::array<PairOps, sizeof...(Q)> mixed_pairs(std::index_sequence<Q...>) {
    return {mixed_entry<List, Q>()...};
}

template <std::size_t N>
void check_pairs(const std::array<PairOps, N>& pairs) {
    Tally t;
    for (const PairOps& p : pairs)
        if (p.run) check_pair(t, p);
    t.finish();
}

std::string ops_str(const FormatOps& o) {
    return str(o.f) + " " + str(o.m);
}

// from_raw, from_int, lowest/highest/lsb, bits, format_name, unary minus.
void check_basics(Tally& t, const FormatOps& o) {
    const Format f = o.f;
    const i64 span = i64(1) << f.w;
    if (o.from_raw) {
        const std::array<i64, 3> want_lhl{f.lo(), f.hi(), overflow(1, f, o.m.o)};
        t.check(o.lowest_highest_lsb == want_lhl, [&] {
            return ops_str(o) + ": lowest/highest/lsb " + std::to_string(o.lowest_highest_lsb[0]) +
                   " " + std::to_string(o.lowest_highest_lsb[1]) + " " +
                   std::to_string(o.lowest_highest_lsb[2]);
        });
        for (i64 r = f.lo() - span - 3; r <= f.hi() + span + 3; ++r) {
            const i64 got = o.from_raw(r), want = overflow(r, f, o.m.o);
            t.check(got == want, [&] {
                return ops_str(o) + ": from_raw(" + std::to_string(r) +
                       ") = " + std::to_string(got) + ", want " + std::to_string(want);
            });
        }
    }
    std::vector<i64> ints;
    for (i64 v = -8 * span; v <= 8 * span; ++v) ints.push_back(v);
    for (const i64 v : {i64(1) << 40, (i64(1) << 40) + 1, i64(3) << 45}) {
        ints.push_back(v);
        ints.push_back(-v);
    }
    for (const i64 v : o.from_int ? ints : std::vector<i64>{}) {
        const i64 got = o.from_int(v), want = expect_convert(Rational(v), f, o.m);
        t.check(got == want, [&] {
            return ops_str(o) + ": from_int(" + std::to_string(v) + ") = " + std::to_string(got) +
                   ", want " + std::to_string(want);
        });
    }
    if (!o.bits) return;
    t.check(o.name() == str(f), [&] { return ops_str(o) + ": format_name " + o.name(); });
    for (i64 r = f.lo(); r <= f.hi(); ++r) {
        const u64 want_bits = static_cast<u64>(((r % span) + span) % span);
        t.check(o.bits(r) == want_bits, [&] {
            return ops_str(o) + ": bits() of raw " + std::to_string(r) + " = " +
                   std::to_string(o.bits(r));
        });
        const Format nf{f.w + 1, f.i + 1, true};
        const i64 neg = o.negate(r);
        t.check(o.negate_f == nf && value(neg, nf) == -value(r, f) && neg >= nf.lo() &&
                    neg <= nf.hi(),
                [&] {
                    return ops_str(o) + ": -x of raw " + std::to_string(r) + " = raw " +
                           std::to_string(neg) + " of " + str(o.negate_f);
                });
    }
}

// to_double, and from_double on exact values, on values between representable points and
// outside the range, and on non-finite values.
void check_doubles(Tally& t, const FormatOps& o) {
    const Format f = o.f;
    for (i64 r = f.lo(); o.to_double && r <= f.hi(); ++r) {
        const double want = to_double(value(r, f));
        const double got = o.to_double(r);
        t.check(got == want, [&] {
            return ops_str(o) + ": to_double of raw " + std::to_string(r) + " = " +
                   std::to_string(got);
        });
    }
    // Offsets within one LSB, in units of the LSB: exact points, ties, near-ties, near-points.
    const Rational offsets[] = {Rational(0),
                                Rational(1, 4),
                                kHalf,
                                Rational(3, 4),
                                Rational(1, i64(1) << 30),
                                kHalf - Rational(1, i64(1) << 30),
                                kHalf + Rational(1, i64(1) << 30),
                                Rational(1) - Rational(1, i64(1) << 30)};
    const i64 span = i64(1) << f.w;
    auto check_at = [&](const Rational& v) {
        const double x = to_double(v);
        const i64 got = o.from_double(x), want = expect_convert(v, f, o.m);
        t.check(got == want, [&] {
            return ops_str(o) + ": from_double(" + str(v) + ") = raw " + std::to_string(got) +
                   ", want " + std::to_string(want);
        });
        const i64 got_neg = o.from_double(-x), want_neg = expect_convert(-v, f, o.m);
        t.check(got_neg == want_neg, [&] {
            return ops_str(o) + ": from_double(-" + str(v) + ") = raw " + std::to_string(got_neg) +
                   ", want " + std::to_string(want_neg);
        });
    };
    for (i64 r = f.lo() - span - 2; r <= f.hi() + span + 2; ++r) {
        for (const Rational& d : offsets) check_at((Rational(r) + d) * pow2(-f.frac()));
    }
    for (int e = -60; e <= 50; ++e) {
        check_at(pow2(e));
        check_at(pow2(e) * Rational(3));
    }
    // Beyond what a Rational holds: huge values are multiples of 2^W LSBs (wrap to 0) or
    // saturate; tiny ones are under half an LSB (round to 0; truncate to 0 or −1 LSB).
    for (const double x :
         {std::ldexp(1.0, 70), std::ldexp(3.0, 200), 1e300, std::numeric_limits<double>::max()}) {
        for (const double sx : {x, -x}) {
            const i64 got = o.from_double(sx);
            const i64 want = o.m.o == Overflow::Wrap ? 0 : sx < 0 ? f.lo() : f.hi();
            t.check(got == want, [&] {
                return ops_str(o) + ": from_double(" + std::to_string(sx) + ") = raw " +
                       std::to_string(got) + ", want " + std::to_string(want);
            });
        }
    }
    for (const double x : {std::ldexp(1.0, -70), 1e-300, std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min()}) {
        for (const double sx : {x, -x}) {
            const i64 got = o.from_double(sx);
            const i64 want = o.m.q == Quant::Trunc && sx < 0 ? overflow(-1, f, o.m.o) : 0;
            t.check(got == want, [&] {
                return ops_str(o) + ": from_double(" + std::to_string(sx) + ") = raw " +
                       std::to_string(got) + ", want " + std::to_string(want);
            });
        }
    }
    t.check(o.from_double(-0.0) == 0, [&] { return ops_str(o) + ": from_double(-0.0)"; });
    for (const double x :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()}) {
        bool threw = false;
        try {
            (void)o.from_double(x);
        } catch (const std::domain_error&) {
            threw = true;
        }
        t.check(threw, [&] { return ops_str(o) + ": from_double(" + std::to_string(x) + ")"; });
    }
}

// Run-time shifts, keep_frac and leading_zeros.
void check_runtime_shifts(Tally& t, const FormatOps& o) {
    const Format f = o.f;
    const int far[] = {30, 63, 64, 65, 127, 128, 129, 200, 1000};
    for (i64 r = f.lo(); r <= f.hi(); ++r) {
        const Rational v = value(r, f);
        auto check_one = [&](const char* what, int n, i64 got, i64 want) {
            t.check(got == want, [&] {
                return ops_str(o) + ": raw " + std::to_string(r) + "." + what + "(" +
                       std::to_string(n) + ") = raw " + std::to_string(got) + ", want " +
                       std::to_string(want);
            });
        };
        for (int n = 0; o.shift_left && n <= f.w + 3; ++n)
            check_one("shift_left", n, o.shift_left(r, n), expect_convert(v * pow2(n), f, o.m));
        for (int n = 0; o.shift_right && n <= f.w + 3; ++n)
            check_one("shift_right", n, o.shift_right(r, n), expect_convert(v * pow2(-n), f, o.m));
        for (const int n : far) {
            if (o.shift_left)
                check_one("shift_left", n, o.shift_left(r, n), overflow_scaled(r, n, f, o.m.o));
            // |r / 2^n| < 1/4 LSB: rounds to 0, truncates to 0 or −1.
            const i64 tiny = o.m.q == Quant::Trunc && r < 0 ? overflow(-1, f, o.m.o) : 0;
            if (o.shift_right) check_one("shift_right", n, o.shift_right(r, n), tiny);
        }
        // keep_frac(n): v quantised to n fraction bits, back in f's grid with f's overflow.
        for (int n = f.frac() - f.w - 3; n <= f.frac() + 2; ++n) {
            const i64 want = n >= f.frac() ? r
                                           : overflow_scaled(quantise(v * pow2(n), o.m.q),
                                                             f.frac() - n, f, o.m.o);
            check_one("keep_frac", n, o.keep_frac(r, n), want);
        }
        for (const int n : {-30, -64, -127, -200}) {
            const i64 q = o.m.q == Quant::Trunc && r < 0 ? -1 : 0; // v / 2^-n is tiny
            check_one("keep_frac", n, o.keep_frac(r, n),
                      overflow_scaled(q, f.frac() - n, f, o.m.o));
        }
        if (o.leading_zeros) {
            int bit_length = 0;
            while (bit_length < 64 && (r >> bit_length) != 0) ++bit_length;
            check_one("leading_zeros", 0, o.leading_zeros(r), f.w - bit_length);
        }
    }
}

void check_compile_time_shifts(Tally& t, const CompileTimeShifts& c) {
    const Format f = c.f;
    for (i64 r = f.lo(); r <= f.hi(); ++r) {
        const std::array<ShiftResult, 2> shl = c.shl(r), shr = c.shr(r);
        for (std::size_t k = 0; k < c.n.size(); ++k) {
            const int n = c.n[k];
            for (const int dir : {1, -1}) {
                const ShiftResult& s = dir > 0 ? shl[k] : shr[k];
                const Format want{f.w, f.i + dir * n, f.s};
                t.check(s.f == want && s.raw == r && s.default_modes &&
                            value(s.raw, s.f) == value(r, f) * pow2(dir * n),
                        [&] {
                            return str(f) + " raw " + std::to_string(r) +
                                   (dir > 0 ? ".shl<" : ".shr<") + std::to_string(n) +
                                   ">() = raw " + std::to_string(s.raw) + " of " + str(s.f);
                        });
            }
        }
    }
}

template <typename... Xs>
constexpr std::array<CompileTimeShifts, sizeof...(Xs)> all_compile_time_shifts(TypeList<Xs...>) {
    return {compile_time_shifts<Xs>()...};
}

// Operators return default-mode types whatever the operands' modes.
using S84 = Fixed<8, 4, Sign::Signed, Quant::RoundHalfEven, Overflow::Saturate>;
using U62 = Fixed<6, 2, Sign::Unsigned, Quant::RoundHalfUp, Overflow::Saturate>;
static_assert(std::is_same_v<decltype(S84{} + S84{}), Fixed<9, 5, Sign::Signed>>);
static_assert(std::is_same_v<decltype(S84{} - U62{}), Fixed<9, 5, Sign::Signed>>);
static_assert(std::is_same_v<decltype(U62{} + U62{}), Fixed<7, 3, Sign::Unsigned>>);
static_assert(std::is_same_v<decltype(U62{} - U62{}), Fixed<7, 3, Sign::Signed>>);
static_assert(std::is_same_v<decltype(S84{} * U62{}), Fixed<14, 6, Sign::Signed>>);
static_assert(std::is_same_v<decltype(-U62{}), Fixed<7, 3, Sign::Signed>>);
static_assert(std::is_same_v<decltype(S84{}.shl<3>()), Fixed<8, 7, Sign::Signed>>);

} // namespace

// ---------------------------------------------------------------------------------------------

TEST_CASE("fixed exhaustive: + - x and back in every mode, each format of 1 to 6 bits") {
    static constexpr auto pairs = same_format_pairs(UpTo4{} + BothSigns<5>{} + BothSigns<6>{});
    check_pairs(pairs);
}
TEST_CASE("fixed exhaustive: + - x and back in every mode, each format of 7 bits") {
    static constexpr auto pairs = same_format_pairs(BothSigns<7>{});
    check_pairs(pairs);
}
TEST_CASE("fixed exhaustive: + - x and back in every mode, each signed 8-bit format") {
    static constexpr auto pairs = same_format_pairs(FormatsOf<8, Sign::Signed>{});
    check_pairs(pairs);
}
TEST_CASE("fixed exhaustive: + - x and back in every mode, each unsigned 8-bit format") {
    static constexpr auto pairs = same_format_pairs(FormatsOf<8, Sign::Unsigned>{});
    check_pairs(pairs);
}
TEST_CASE("fixed exhaustive: + - x, compare, convert, every pair of formats of up to 4 bits") {
    static constexpr auto pairs =
        mixed_pairs<UpTo4>(std::make_index_sequence<Types<UpTo4>::size * Types<UpTo4>::size>{});
    check_pairs(pairs);
}

TEST_CASE("fixed exhaustive: from_raw, from_int, bits, lowest, highest, lsb, format_name, -x") {
    Tally t;
    for (const FormatOps& o : kFormatOps) check_basics(t, o);
    t.finish();
}
TEST_CASE("fixed exhaustive: to_double and from_double") {
    Tally t;
    for (const FormatOps& o : kFormatOps) check_doubles(t, o);
    t.finish();
}
TEST_CASE("fixed exhaustive: shift_left, shift_right, keep_frac, leading_zeros") {
    Tally t;
    for (const FormatOps& o : kFormatOps) check_runtime_shifts(t, o);
    t.finish();
}
TEST_CASE("fixed exhaustive: shl<N> and shr<N>") {
    static constexpr auto shifts = all_compile_time_shifts(UpTo8{});
    Tally t;
    for (const CompileTimeShifts& c : shifts) check_compile_time_shifts(t, c);
    t.finish();
}
