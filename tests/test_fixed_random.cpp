// Randomised tests of texsim::Fixed (include/texsim/fixed.hpp) for formats of 9 to 64 bits,
// against exact 128-bit integer arithmetic written here, independently of fixed.hpp.
//
// The generator is std::mt19937_64 seeded with kSeed, so every run draws the same cases. A
// value is raw · 2^-frac with raw and frac held exactly; + − × are exact integer operations on
// aligned raws; a conversion floors, rounds or saturates by the mathematical definitions
// (sign and magnitude, remainder against one half, residue modulo 2^W). Nothing from
// texsim::detail is used to compute an expectation.
//
// What is covered: 20 pairs of formats (up to 48 bits, and 64-bit ones whose products are 127
// and 128 bits wide) × 60 000 random operand pairs: a+b, a−b, a×b exactly, each converted into
// both operand formats with all six modes, each operand converted into the other format, and
// <=>, ==, <; 18 formats × 40 000 raws: to_double, from_double(to_double(x)) and random doubles
// with every mode, from_int; the same raws through shift_left, shift_right, keep_frac with
// every mode and leading_zeros; comparisons of formats 100 to 400 bits apart.
//
// Every mismatch is counted; the first few are printed with their inputs, and each test case
// requires the count to be zero.

#include <texsim/fixed.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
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
__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

constexpr u64 kSeed = 0x7E78F2D87BE9482AULL;

std::string str(i128 v) {
    if (v == 0) return "0";
    const bool neg = v < 0;
    u128 m = neg ? u128(0) - u128(v) : u128(v);
    std::string s;
    while (m != 0) {
        s.insert(s.begin(), char('0' + int(m % 10)));
        m /= 10;
    }
    if (neg) s.insert(s.begin(), '-');
    return s;
}

// ---------------------------------------------------------------------------------------------
// Formats, modes and the reference arithmetic.

struct Format {
    int w = 1;     // total bits
    int i = 0;     // integer bits
    bool s = true; // signed

    constexpr int frac() const { return w - i; }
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

// 2^k for 0 ≤ k ≤ 126, as i128.
i128 pow2(int k) {
    if (k < 0 || k > 126) throw std::logic_error("pow2 out of range");
    return i128(1) << k;
}

// The raw range of a format of up to 128 bits, from the definition: [−2^(W−1), 2^(W−1)) or
// [0, 2^W).
i128 lo_of(const Format& f) {
    if (!f.s) return 0;
    return f.w == 128 ? -pow2(126) * 2 : -pow2(f.w - 1);
}
i128 hi_of(const Format& f) {
    if (f.s) return f.w == 128 ? (pow2(126) - 1) * 2 + 1 : pow2(f.w - 1) - 1;
    return f.w == 127 ? (pow2(126) - 1) * 2 + 1 : pow2(f.w) - 1;
}

struct Mode {
    Quant q;
    Overflow o;
};
constexpr std::array<Mode, 6> kModes{{{Quant::Trunc, Overflow::Wrap},
                                      {Quant::Trunc, Overflow::Saturate},
                                      {Quant::RoundHalfUp, Overflow::Wrap},
                                      {Quant::RoundHalfUp, Overflow::Saturate},
                                      {Quant::RoundHalfEven, Overflow::Wrap},
                                      {Quant::RoundHalfEven, Overflow::Saturate}}};

std::string str(const Mode& m) {
    return std::string(texsim::to_string(m.q)) + "/" + texsim::to_string(m.o);
}

u128 magnitude(i128 r) {
    return r < 0 ? u128(0) - u128(r) : u128(r);
}

// The integer r / 2^k (k ≥ 1) rounds to under mode q, from the sign, the magnitude and the
// remainder: floor, then one up when the part above the floor exceeds one half (or equals it,
// per the mode).
i128 quantise(i128 r, int k, Quant q) {
    if (k >= 128) {
        // |r| ≤ 2^127 ≤ 2^(k−1): floor is 0 or −1; any rounding mode gives 0 (the only tie,
        // r = −2^127 with k = 128, goes up to 0, which is also the even neighbour).
        if (q != Quant::Trunc) return 0;
        return r < 0 ? -1 : 0;
    }
    const u128 m = magnitude(r);
    const u128 unit = u128(1) << k; // k ≤ 127
    const u128 quo = m >> k, rem = m & (unit - 1);
    i128 floor_q = 0;
    u128 above = 0; // r/2^k − floor, times 2^k
    if (r >= 0) {
        floor_q = i128(quo);
        above = rem;
    } else if (rem == 0) {
        floor_q = -i128(quo);
    } else {
        floor_q = -i128(quo) - 1;
        above = unit - rem;
    }
    const u128 half = unit >> 1;
    switch (q) {
    case Quant::Trunc:
        return floor_q;
    case Quant::RoundHalfUp:
        return above >= half ? floor_q + 1 : floor_q;
    case Quant::RoundHalfEven:
        if (above > half) return floor_q + 1;
        if (above < half) return floor_q;
        return (floor_q % 2 == 0) ? floor_q : floor_q + 1;
    }
    throw std::logic_error("unknown Quant");
}

// The residue of t modulo 2^W in [lo, lo + 2^W), for W ≤ 64, given t mod 2^W in [0, 2^W).
i128 wrap_residue(u128 t_mod, const Format& d) {
    const u128 m = u128(1) << d.w;
    if (!d.s) return i128(t_mod);
    return t_mod >= (m >> 1) ? i128(t_mod) - i128(m) : i128(t_mod);
}
// r mod 2^W in [0, 2^W), W ≤ 64, by the mathematical definition.
u128 mod_pow2(i128 r, const Format& d) {
    const i128 m = i128(u128(1) << d.w);
    i128 res = r % m; // truncated toward zero
    if (res < 0) res += m;
    return u128(res);
}

i128 overflow(i128 q, const Format& d, Overflow o) {
    const i128 lo = lo_of(d), hi = hi_of(d);
    if (o == Overflow::Saturate) return q < lo ? lo : q > hi ? hi : q;
    return wrap_residue(mod_pow2(q, d), d);
}

// The raw that the value r · 2^-from_frac must become in format d (W ≤ 64) under mode m.
i128 ref_convert(i128 r, int from_frac, const Format& d, const Mode& m) {
    if (d.w > 64) throw std::logic_error("ref_convert: destination wider than 64 bits");
    const int k = from_frac - d.frac();
    if (k > 0) return overflow(quantise(r, k, m.q), d, m.o);
    const int up = -k; // exact: t = r · 2^up
    if (r == 0) return 0;
    if (m.o == Overflow::Wrap) {
        if (up >= d.w) return 0; // a multiple of 2^W
        // (r · 2^up) mod 2^W = ((r mod 2^W) · 2^up) mod 2^W, and the product is below 2^128.
        const u128 t = mod_pow2(r, d) << up;
        return wrap_residue(t % (u128(1) << d.w), d);
    }
    // Saturate: t is out of range as soon as |r| ≥ 2^(64 − up) (the range is within ±2^64).
    if (up >= 64 || magnitude(r) >= (u128(1) << (64 - up))) return r < 0 ? lo_of(d) : hi_of(d);
    return overflow(r * pow2(up), d, m.o);
}

// Exact sums, differences and products of raws, with the result on the finer grid.
i128 checked_add(i128 a, i128 b) {
    i128 r = 0;
    if (__builtin_add_overflow(a, b, &r)) throw std::overflow_error("reference overflow");
    return r;
}
i128 checked_mul(i128 a, i128 b) {
    i128 r = 0;
    if (__builtin_mul_overflow(a, b, &r)) throw std::overflow_error("reference overflow");
    return r;
}
i128 align(i128 r, int from_frac, int to_frac) {
    return to_frac == from_frac ? r : checked_mul(r, pow2(to_frac - from_frac));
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

// Exact ordering of ra · 2^-fa against rb · 2^-fb (|ra|, |rb| < 2^64) by sign, then by the
// position of the leading one, then by the magnitudes aligned at the leading one.
int ref_compare(i128 ra, int fa, i128 rb, int fb) {
    const int sa = ra < 0 ? -1 : ra > 0, sb = rb < 0 ? -1 : rb > 0;
    if (sa != sb) return sa < sb ? -1 : 1;
    if (sa == 0) return 0;
    u128 ma = magnitude(ra), mb = magnitude(rb);
    int la = 0, lb = 0; // bit lengths
    while ((ma >> la) != 0) ++la;
    while ((mb >> lb) != 0) ++lb;
    const long ea = long(la) - fa, eb = long(lb) - fb; // value in [2^(e−1), 2^e)
    int mag = 0;
    if (ea != eb) {
        mag = ea < eb ? -1 : 1;
    } else {
        if (la < lb) ma <<= (lb - la);
        if (lb < la) mb <<= (la - lb);
        mag = ma < mb ? -1 : ma > mb ? 1 : 0;
    }
    return sa > 0 ? mag : -mag;
}

// ---------------------------------------------------------------------------------------------
// Mismatch bookkeeping.

struct Tally {
    u64 checks = 0;
    u64 failures = 0;
    u64 cases = 0;
    std::vector<std::string> first;

    template <typename Describe>
    void check(bool ok, Describe&& describe) {
        ++checks;
        if (ok) return;
        ++failures;
        if (first.size() < 12) first.push_back(describe());
    }
    void finish() {
        for (const std::string& m : first) MESSAGE(m);
        CHECK(cases > 0); // with --success, shows how many cases and checks ran
        CHECK(checks > 0);
        REQUIRE(failures == 0);
    }
};

std::string raw_str(const Format& f, i128 raw) {
    return str(f) + " raw " + str(raw);
}

// ---------------------------------------------------------------------------------------------
// Random raws: uniform over the range, or of a random bit length (so that small values, exact
// ties and carries are common), or one of the range's edges.

struct Rng {
    std::mt19937_64 gen{kSeed};

    u64 bits() { return gen(); }
    int below(int n) { return int(gen() % u64(n)); }

    i128 raw(const Format& f) {
        const i128 lo = lo_of(f), hi = hi_of(f);
        const int pick = below(16);
        if (pick == 0) {
            const i128 edges[] = {lo, hi, 0, 1, lo + 1, hi - 1, f.s ? -1 : 2};
            return edges[below(7)];
        }
        const int len = pick < 8 ? f.w : 1 + below(f.w); // magnitude bits
        u128 m = (u128(bits()) << 64) | bits();
        m &= len >= 128 ? ~u128(0) : (u128(1) << len) - 1;
        if (f.s) {
            // A signed raw of `len` bits: sign-extend bit len−1.
            const u128 sign_bit = u128(1) << (len - 1);
            i128 v = (m & sign_bit) ? i128(m - sign_bit) - i128(sign_bit) : i128(m);
            if (v < lo) v = lo;
            if (v > hi) v = hi;
            return v;
        }
        const i128 v = i128(m);
        return v > hi ? hi : v;
    }
};

// ---------------------------------------------------------------------------------------------
// The thin instantiated part: run fixed.hpp on raws, hand back raws.

template <typename X>
i128 raw_of(const X& x) {
    return i128(x.raw());
}

// Format X with mode kModes[M].
template <typename X, std::size_t M>
using WithMode = Fixed<X::width, X::int_bits, X::sign, kModes[M].q, kModes[M].o>;

template <int W, int I, Sign S, std::size_t M, typename X>
i128 convert_with(const X& x) {
    return raw_of(Fixed<W, I, S, kModes[M].q, kModes[M].o>(x));
}

template <typename D, typename X>
std::array<i128, 6> convert6(const X& x) {
    return [&]<std::size_t... M>(std::index_sequence<M...>) {
        return std::array<i128, 6>{convert_with<D::width, D::int_bits, D::sign, M>(x)...};
    }
    (std::make_index_sequence<6>{});
}

struct PairResult {
    std::array<Format, 3> f;          // formats of a+b, a−b, a×b
    std::array<i128, 3> raw{};        // their raws
    std::array<i128, 2> operands{};   // a.raw(), b.raw() after from_raw
    std::array<i128, 6> into[3][2]{}; // result k converted into A (0) or B (1), each mode
    std::array<i128, 6> b_to_a{}, a_to_b{};
    int cmp = 0;                 // sign of a <=> b
    bool eq = false, lt = false; // a == b, a < b
};

template <typename A, typename B>
void run_pair(i128 ra, i128 rb, PairResult& r) {
    const A a = A::from_raw(ra);
    const B b = B::from_raw(rb);
    const auto sum = a + b;
    const auto diff = a - b;
    const auto prod = a * b;
    r.f = {format_of<decltype(sum)>(), format_of<decltype(diff)>(), format_of<decltype(prod)>()};
    r.raw = {raw_of(sum), raw_of(diff), raw_of(prod)};
    r.operands = {raw_of(a), raw_of(b)};
    r.into[0][0] = convert6<A>(sum);
    r.into[0][1] = convert6<B>(sum);
    r.into[1][0] = convert6<A>(diff);
    r.into[1][1] = convert6<B>(diff);
    r.into[2][0] = convert6<A>(prod);
    r.into[2][1] = convert6<B>(prod);
    r.b_to_a = convert6<A>(b);
    r.a_to_b = convert6<B>(a);
    const std::strong_ordering c = a <=> b;
    r.cmp = c < 0 ? -1 : c > 0 ? 1 : 0;
    r.eq = a == b;
    r.lt = a < b;
}

struct PairOps {
    Format a, b;
    void (*run)(i128, i128, PairResult&);
};
template <typename A, typename B>
constexpr PairOps pair_ops() {
    return {format_of<A>(), format_of<B>(), &run_pair<A, B>};
}

// One format with each mode: from_double, from_int, to_double, the run-time shifts, keep_frac
// and (unsigned formats) leading_zeros.
struct UnaryOps {
    Format f;
    std::array<i128 (*)(double), 6> from_double;
    std::array<i128 (*)(i64), 6> from_int;
    std::array<i128 (*)(i128, int), 6> shift_left, shift_right, keep_frac;
    double (*to_double)(i128);
    int (*leading_zeros)(i128); // null for signed formats
};
template <typename X>
constexpr UnaryOps unary_ops() {
    UnaryOps o = []<std::size_t... M>(std::index_sequence<M...>) {
        using R = i128 (*)(i128, int);
        return UnaryOps{
            format_of<X>(),
            {[](double x) { return raw_of(WithMode<X, M>::from_double(x)); }...},
            {[](i64 v) { return raw_of(WithMode<X, M>::from_int(v)); }...},
            {R([](i128 r, int n) { return raw_of(WithMode<X, M>::from_raw(r).shift_left(n)); })...},
            {R([](i128 r, int n) {
                return raw_of(WithMode<X, M>::from_raw(r).shift_right(n));
            })...},
            {R([](i128 r, int n) { return raw_of(WithMode<X, M>::from_raw(r).keep_frac(n)); })...},
            [](i128 raw) { return X::from_raw(raw).to_double(); },
            nullptr};
    }
    (std::make_index_sequence<6>{});
    if constexpr (!X::is_signed)
        o.leading_zeros = [](i128 r) { return X::from_raw(r).leading_zeros(); };
    return o;
}

// Comparison only, for formats too far apart for + − × to have a result type.
struct CompareOps {
    Format a, b;
    void (*run)(i128, i128, int&, bool&, bool&);
};
template <typename A, typename B>
constexpr CompareOps compare_ops() {
    return {format_of<A>(), format_of<B>(), [](i128 ra, i128 rb, int& c, bool& eq, bool& lt) {
                const A a = A::from_raw(ra);
                const B b = B::from_raw(rb);
                const std::strong_ordering o = a <=> b;
                c = o < 0 ? -1 : o > 0 ? 1 : 0;
                eq = a == b;
                lt = a < b;
            }};
}

// ---------------------------------------------------------------------------------------------
// The formats.

using S12_4 = Fixed<16, 12>;
using U10_14 = Fixed<24, 10, Sign::Unsigned>;
using S1_31 = Fixed<32, 1>;
using U0_32 = Fixed<32, 0, Sign::Unsigned>;
using S17_m3 = Fixed<14, 17>; // I > W: LSB = 8
using Sm5_25 = Fixed<20, -5>; // I < 0: |value| < 1/32
using S24_24 = Fixed<48, 24>;
using U48_0 = Fixed<48, 48, Sign::Unsigned>;
using S9_39 = Fixed<48, 9>;
using U33_0 = Fixed<33, 33, Sign::Unsigned>;
using S3_44 = Fixed<47, 3>;
using U20_20 = Fixed<40, 20, Sign::Unsigned>;
using S40_m8 = Fixed<32, 40>; // LSB = 256
using S32_32 = Fixed<64, 32>;
using S64_0 = Fixed<64, 64>;
using U64_0 = Fixed<64, 64, Sign::Unsigned>;
using U63_0 = Fixed<63, 63, Sign::Unsigned>;
using U0_64 = Fixed<64, 0, Sign::Unsigned>;
using U0_63 = Fixed<63, 0, Sign::Unsigned>;
using S1_63 = Fixed<64, 1>;
using S0_64 = Fixed<64, 0>;

// Pairs whose sum, difference and product all fit the 128-bit container. The last ones have
// 127- and 128-bit products: u64 × u63 → u127, s64 × s64 → s128, s1.63 × u0.64 → s128 with
// 127 fraction bits (converting it to a few fraction bits drops 120 or more bits).
constexpr PairOps kPairs[] = {
    pair_ops<S12_4, S12_4>(),   pair_ops<S12_4, U10_14>(),  pair_ops<U10_14, U0_32>(),
    pair_ops<S1_31, S1_31>(),   pair_ops<U0_32, S1_31>(),   pair_ops<S17_m3, Sm5_25>(),
    pair_ops<S24_24, S24_24>(), pair_ops<S24_24, U48_0>(),  pair_ops<S9_39, S3_44>(),
    pair_ops<U48_0, U33_0>(),   pair_ops<U20_20, S9_39>(),  pair_ops<S3_44, U0_32>(),
    pair_ops<S40_m8, S12_4>(),  pair_ops<S32_32, S32_32>(), pair_ops<S64_0, S64_0>(),
    pair_ops<U64_0, U63_0>(),   pair_ops<U0_64, U0_63>(),   pair_ops<S1_63, U0_64>(),
    pair_ops<S0_64, S1_63>(),   pair_ops<S32_32, S12_4>(),
};
constexpr int kCasesPerPair = 60000;

constexpr UnaryOps kUnaryOps[] = {
    unary_ops<S12_4>(),  unary_ops<U10_14>(), unary_ops<S1_31>(),  unary_ops<U0_32>(),
    unary_ops<S17_m3>(), unary_ops<Sm5_25>(), unary_ops<S24_24>(), unary_ops<U48_0>(),
    unary_ops<S9_39>(),  unary_ops<U33_0>(),  unary_ops<S3_44>(),  unary_ops<U20_20>(),
    unary_ops<S40_m8>(), unary_ops<S32_32>(), unary_ops<S64_0>(),  unary_ops<U64_0>(),
    unary_ops<U0_64>(),  unary_ops<S1_63>(),
};
constexpr int kUnaryCasesPerFormat = 40000;

// Formats far apart: aligning them for a comparison needs shifts of 100 to 400 bits.
constexpr CompareOps kComparePairs[] = {
    compare_ops<Fixed<64, 0>, Fixed<64, 100>>(),
    compare_ops<Fixed<64, 100>, Fixed<64, -70, Sign::Unsigned>>(),
    compare_ops<Fixed<8, 120>, Fixed<64, -70, Sign::Unsigned>>(),
    compare_ops<Fixed<64, 64, Sign::Unsigned>, Fixed<64, -64>>(),
    compare_ops<Fixed<32, 200>, Fixed<32, -200>>(),
    compare_ops<Fixed<64, 130>, Fixed<64, 2>>(),
    compare_ops<Fixed<48, 24>, Fixed<64, 24>>(),
    compare_ops<Fixed<16, 8, Sign::Unsigned>, Fixed<64, 40>>(),
    compare_ops<Fixed<64, 1>, Fixed<64, 128>>(),
    compare_ops<Fixed<64, 0, Sign::Unsigned>, Fixed<64, 129>>(),
};
constexpr int kCompareCasesPerPair = 25000;

// ---------------------------------------------------------------------------------------------
// The checks.

void check_pair_case(Tally& t, const PairOps& p, i128 ra, i128 rb) {
    const Format fa = p.a, fb = p.b;
    PairResult r;
    p.run(ra, rb, r);
    ++t.cases;
    auto ctx = [&] { return "a = " + raw_str(fa, ra) + ", b = " + raw_str(fb, rb) + ": "; };
    t.check(r.operands[0] == ra && r.operands[1] == rb, [&] { return ctx() + "from_raw"; });

    const int fr[3] = {std::max(fa.frac(), fb.frac()), std::max(fa.frac(), fb.frac()),
                       fa.frac() + fb.frac()};
    const i128 exact[3] = {checked_add(align(ra, fa.frac(), fr[0]), align(rb, fb.frac(), fr[0])),
                           checked_add(align(ra, fa.frac(), fr[1]), -align(rb, fb.frac(), fr[1])),
                           checked_mul(ra, rb)};
    const Format want_f[3] = {sum_format(fa, fb), diff_format(fa, fb), prod_format(fa, fb)};
    const char* const op[3] = {"a+b", "a-b", "a*b"};
    for (int k = 0; k < 3; ++k) {
        t.check(r.f[k] == want_f[k] && want_f[k].frac() == fr[k] && r.raw[k] == exact[k] &&
                    exact[k] >= lo_of(want_f[k]) && exact[k] <= hi_of(want_f[k]),
                [&] {
                    return ctx() + op[k] + " = raw " + str(r.raw[k]) + " of " + str(r.f[k]) +
                           ", want raw " + str(exact[k]) + " of " + str(want_f[k]);
                });
        for (int d = 0; d < 2; ++d) {
            const Format fd = d == 0 ? fa : fb;
            for (std::size_t m = 0; m < 6; ++m) {
                const i128 want = ref_convert(exact[k], fr[k], fd, kModes[m]);
                t.check(r.into[k][d][m] == want, [&] {
                    return ctx() + op[k] + " = raw " + str(exact[k]) + " of " + str(want_f[k]) +
                           " into " + str(fd) + " " + str(kModes[m]) + ": raw " +
                           str(r.into[k][d][m]) + ", want " + str(want);
                });
            }
        }
    }
    for (std::size_t m = 0; m < 6; ++m) {
        const i128 want_ba = ref_convert(rb, fb.frac(), fa, kModes[m]);
        t.check(r.b_to_a[m] == want_ba, [&] {
            return ctx() + "b into " + str(fa) + " " + str(kModes[m]) + ": raw " +
                   str(r.b_to_a[m]) + ", want " + str(want_ba);
        });
        const i128 want_ab = ref_convert(ra, fa.frac(), fb, kModes[m]);
        t.check(r.a_to_b[m] == want_ab, [&] {
            return ctx() + "a into " + str(fb) + " " + str(kModes[m]) + ": raw " +
                   str(r.a_to_b[m]) + ", want " + str(want_ab);
        });
    }
    const int want_cmp = ref_compare(ra, fa.frac(), rb, fb.frac());
    t.check(r.cmp == want_cmp && r.eq == (want_cmp == 0) && r.lt == (want_cmp < 0), [&] {
        return ctx() + "<=> gives " + std::to_string(r.cmp) + ", want " + std::to_string(want_cmp);
    });
}

// A double m · 2^e with |m| < 2^53, exactly.
struct ExactDouble {
    i64 m;
    int e;
    double value() const { return std::ldexp(static_cast<double>(m), e); }
};

void check_double_case(Tally& t, const UnaryOps& o, Rng& rng, i128 raw) {
    const Format f = o.f;
    ++t.cases;
    auto ctx = [&] { return raw_str(f, raw) + ": "; };
    // to_double: exact up to 53 bits, else the nearest double (long double holds 64 bits).
    const double x = o.to_double(raw);
    double want_x = 0;
    if (f.w <= 53) {
        want_x = std::ldexp(static_cast<double>(static_cast<i64>(raw)), -f.frac());
    } else {
        const long double exact = static_cast<long double>(raw); // exact: |raw| < 2^64
        want_x = std::ldexp(static_cast<double>(exact), -f.frac());
    }
    t.check(x == want_x, [&] { return ctx() + "to_double = " + std::to_string(x); });
    // from_double(to_double(x)) is the identity when to_double is exact.
    if (f.w <= 53) {
        for (std::size_t m = 0; m < 6; ++m) {
            const i128 back = o.from_double[m](x);
            t.check(back == raw, [&] {
                return ctx() + "from_double(to_double) " + str(kModes[m]) + " = raw " + str(back);
            });
        }
    }
    // A random double near the range: m · 2^e, e spread from far below the LSB to above the
    // top bit.
    ExactDouble d{static_cast<i64>(rng.bits() >> 11), 0};
    if (rng.bits() & 1) d.m = -d.m;
    d.m >>= rng.below(53); // fewer significant bits, so that exact points and ties occur
    d.e = -f.frac() - 60 + rng.below(f.w + 80) - (53 - 1);
    d.e += rng.below(53);
    const double y = d.value();
    for (std::size_t m = 0; m < 6; ++m) {
        const i128 got = o.from_double[m](y);
        const i128 want = ref_convert(i128(d.m), -d.e, f, kModes[m]);
        t.check(got == want, [&] {
            return ctx() + "from_double(" + std::to_string(d.m) + " * 2^" + std::to_string(d.e) +
                   ") " + str(kModes[m]) + " = raw " + str(got) + ", want " + str(want);
        });
    }
    // from_int on a random integer of random length.
    const i64 v = static_cast<i64>(rng.bits()) >> rng.below(64);
    for (std::size_t m = 0; m < 6; ++m) {
        const i128 got = o.from_int[m](v);
        const i128 want = ref_convert(i128(v), 0, f, kModes[m]);
        t.check(got == want, [&] {
            return ctx() + "from_int(" + std::to_string(v) + ") " + str(kModes[m]) + " = raw " +
                   str(got) + ", want " + str(want);
        });
    }
}

// shift_left(n), shift_right(n), keep_frac(n) with each mode, and leading_zeros.
void check_shift_case(Tally& t, const UnaryOps& o, Rng& rng, i128 raw) {
    const Format f = o.f;
    ++t.cases;
    auto ctx = [&] { return raw_str(f, raw) + ": "; };
    // Mostly small amounts, sometimes far beyond the width.
    const int n = rng.below(4) == 0 ? rng.below(300) : rng.below(f.w + 3);
    const int keep = f.frac() - rng.below(f.w + (rng.below(4) == 0 ? 200 : 4)) + 2;
    for (std::size_t m = 0; m < 6; ++m) {
        // value · 2^±n is raw with F ∓ n fraction bits, brought into the format.
        const i128 want_l = ref_convert(raw, f.frac() - n, f, kModes[m]);
        const i128 want_r = ref_convert(raw, f.frac() + n, f, kModes[m]);
        const i128 got_l = o.shift_left[m](raw, n), got_r = o.shift_right[m](raw, n);
        t.check(got_l == want_l && got_r == want_r, [&] {
            return ctx() + "shift_left/right(" + std::to_string(n) + ") " + str(kModes[m]) +
                   " = raw " + str(got_l) + " / " + str(got_r) + ", want " + str(want_l) + " / " +
                   str(want_r);
        });
        // keep_frac(k): quantised to k fraction bits, then back on the format's grid (exact
        // left shift) with its overflow mode.
        i128 want_k = raw;
        if (keep < f.frac()) {
            const i128 q = quantise(raw, f.frac() - keep, kModes[m].q);
            want_k = ref_convert(q, keep, f, kModes[m]);
        }
        const i128 got_k = o.keep_frac[m](raw, keep);
        t.check(got_k == want_k, [&] {
            return ctx() + "keep_frac(" + std::to_string(keep) + ") " + str(kModes[m]) + " = raw " +
                   str(got_k) + ", want " + str(want_k);
        });
    }
    if (o.leading_zeros) {
        int len = 0;
        while (len < 128 && (magnitude(raw) >> len) != 0) ++len;
        const int got = o.leading_zeros(raw);
        t.check(got == f.w - len, [&] {
            return ctx() + "leading_zeros = " + std::to_string(got) + ", want " +
                   std::to_string(f.w - len);
        });
    }
}

} // namespace

// ---------------------------------------------------------------------------------------------

TEST_CASE("fixed random: + - x exactly, conversions in every mode, comparisons (9 to 64 bits)") {
    Tally t;
    Rng rng;
    for (const PairOps& p : kPairs) {
        for (int n = 0; n < kCasesPerPair; ++n) {
            const i128 ra = rng.raw(p.a), rb = rng.raw(p.b);
            check_pair_case(t, p, ra, rb);
        }
    }
    CHECK(t.cases == u64(std::size(kPairs)) * kCasesPerPair);
    t.finish();
}

TEST_CASE("fixed random: to_double, from_double round trips and from_int") {
    Tally t;
    Rng rng;
    for (const UnaryOps& o : kUnaryOps)
        for (int n = 0; n < kUnaryCasesPerFormat; ++n) check_double_case(t, o, rng, rng.raw(o.f));
    t.finish();
}

TEST_CASE("fixed random: shift_left, shift_right, keep_frac, leading_zeros") {
    Tally t;
    Rng rng;
    for (const UnaryOps& o : kUnaryOps)
        for (int n = 0; n < kUnaryCasesPerFormat; ++n) check_shift_case(t, o, rng, rng.raw(o.f));
    t.finish();
}

TEST_CASE("fixed random: comparisons between formats 100 to 400 bits apart") {
    Tally t;
    Rng rng;
    for (const CompareOps& p : kComparePairs) {
        for (int n = 0; n < kCompareCasesPerPair; ++n) {
            i128 ra = rng.raw(p.a), rb = rng.raw(p.b);
            if (n % 16 == 0) ra = 0;
            if (n % 16 == 1) rb = 0;
            int c = 0;
            bool eq = false, lt = false;
            p.run(ra, rb, c, eq, lt);
            ++t.cases;
            const int want = ref_compare(ra, p.a.frac(), rb, p.b.frac());
            t.check(c == want && eq == (want == 0) && lt == (want < 0), [&] {
                return raw_str(p.a, ra) + " <=> " + raw_str(p.b, rb) + " gives " +
                       std::to_string(c) + ", want " + std::to_string(want);
            });
        }
    }
    t.finish();
}

// Regression cases for the fixes to fixed.hpp: the widest full-precision results.
TEST_CASE("fixed random: 127- and 128-bit results") {
    using P = decltype(S64_0{} * S64_0{});
    static_assert(P::width == 128 && P::is_signed);
    static_assert(P::raw_min < 0 && P::raw_max > 0 && P::raw_max == -(P::raw_min + 1));
    using Q = decltype(U64_0{} * U63_0{});
    static_assert(Q::width == 127 && !Q::is_signed && Q::raw_min == 0);
    static_assert(Q::raw_max == i128((u128(1) << 127) - 1));

    const auto m = S64_0::from_raw(std::numeric_limits<i64>::min());
    CHECK(str((m * m).raw()) == str(i128(1) << 126));
    CHECK(str(P::lowest().raw()) == str(P::raw_min));
    CHECK(str(P::highest().raw()) == str(P::raw_max));

    // u0.64 × u0.63 just above one half, rounded to an integer: 127 bits are dropped.
    const auto a = U0_64::from_raw(~u64(0));            // 1 − 2^-64
    const auto b = U0_63::from_raw((i64(1) << 62) + 1); // 1/2 + 2^-63
    const auto p = a * b;                               // 1/2 + 2^-63 − 2^-65 − 2^-127 > 1/2
    static_assert(decltype(p)::frac_bits == 127);
    CHECK(Fixed<8, 8, Sign::Unsigned, Quant::RoundHalfUp>(p).raw() == 1);
    CHECK(Fixed<8, 8, Sign::Unsigned, Quant::RoundHalfEven>(p).raw() == 1);
    CHECK(Fixed<8, 8, Sign::Unsigned, Quant::Trunc>(p).raw() == 0);
    // s0.64 × u0.64 = −1/2 + 2^-65 (128 fraction bits), to one fraction bit (127 bits dropped):
    // nearer −1/2 than 0.
    const auto c = S0_64::from_raw(std::numeric_limits<i64>::min()) * U0_64::from_raw(~u64(0));
    CHECK(Fixed<8, 7, Sign::Signed, Quant::RoundHalfUp>(c).raw() == -1);
    CHECK(Fixed<8, 7, Sign::Signed, Quant::RoundHalfEven>(c).raw() == -1);
}
