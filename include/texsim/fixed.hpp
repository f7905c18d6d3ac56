// Bit-accurate fixed-point numbers (SPEC §3), in the spirit of Algorithmic C's ac_fixed.
//
// Fixed<W, I, S, Q, O> holds W bits, I of them integer bits (I may be negative or exceed W),
// so the value is raw · 2^-(W−I). S is the signedness, Q the quantisation mode and O the
// overflow mode. Arithmetic (+ − × and the compile-time shifts) returns a type wide enough
// for the exact result; quantisation and overflow happen only on conversion to a type, and
// it is the destination's Q and O that apply. Everything is integer arithmetic with no
// undefined behaviour: raw values live in int64 (or __int128 past 63 bits), and all
// re-alignment is done in 128-bit two's complement with explicit masking.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <compare>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace texsim {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

enum class Sign : bool { Unsigned = false, Signed = true };

// How bits below the destination's LSB are dropped.
enum class Quant : std::uint8_t {
    Trunc,         // toward −∞ (two's-complement truncation, ac_fixed AC_TRN)
    RoundHalfUp,   // to nearest, ties toward +∞ (AC_RND)
    RoundHalfEven, // to nearest, ties to even (AC_RND_CONV)
};

// What happens to values outside the destination's range.
enum class Overflow : std::uint8_t {
    Wrap,     // keep the low W bits (two's complement modulo 2^W)
    Saturate, // clamp to the nearest representable value
};

constexpr const char* to_string(Quant q) {
    switch (q) {
    case Quant::Trunc:
        return "trunc";
    case Quant::RoundHalfUp:
        return "round_half_up";
    case Quant::RoundHalfEven:
        return "round_half_even";
    }
    return "?";
}
constexpr const char* to_string(Overflow o) {
    return o == Overflow::Wrap ? "wrap" : "saturate";
}

namespace detail {

// Range of a W-bit raw value (w ≤ 128 signed, w ≤ 127 unsigned). Computed in u128 so that the
// widest formats (s128, u127: full-precision products of 64-bit operands) do not overflow i128.
constexpr i128 raw_min(int w, bool s) {
    return s ? i128(~u128(0) << (w - 1)) : i128(0);
}
constexpr i128 raw_max(int w, bool s) {
    return i128((u128(1) << (s ? w - 1 : w)) - 1);
}

// floor(r / 2^k) for k ≥ 0, defined for every k.
constexpr i128 floor_shift(i128 r, int k) {
    if (k <= 0) return r;
    if (k >= 127) return r < 0 ? -1 : 0;
    return r >> k; // arithmetic shift: floor division (defined in C++20)
}

// Drops k ≥ 0 low bits of r with quantisation mode q. Exact for every k.
constexpr i128 drop_bits(i128 r, int k, Quant q) {
    if (k <= 0) return r;
    const i128 fl = floor_shift(r, k);
    if (q == Quant::Trunc) return fl;
    // k ≥ 128: −2^127 ≤ r < 2^127, so r / 2^k lies in [−1/2, 1/2) and rounds to 0 in both modes
    // (the one tie, −1/2, goes up to 0 and is also even). k = 127 is not special: r / 2^127 lies
    // in [−1, 1) and may round to ±1, so it takes the general path below.
    if (k >= 128) return 0;
    const i128 rem = i128(u128(r) & ((u128(1) << k) - 1)); // r − fl·2^k, in [0, 2^k)
    const i128 half = i128(1) << (k - 1);
    if (rem > half) return fl + 1;
    if (rem < half) return fl;
    // An exact tie.
    if (q == Quant::RoundHalfUp) return fl + 1;
    return (fl & 1) ? fl + 1 : fl;
}

// Applies overflow mode o for a W-bit destination of signedness s.
constexpr i128 fit(i128 r, int w, bool s, Overflow o) {
    const i128 lo = raw_min(w, s), hi = raw_max(w, s);
    if (r >= lo && r <= hi) return r;
    if (o == Overflow::Saturate) return r < lo ? lo : hi;
    const u128 mask = w >= 128 ? ~u128(0) : (u128(1) << w) - 1;
    u128 bits = u128(r) & mask;
    if (s && w < 128 && ((bits >> (w - 1)) & 1)) bits |= ~mask; // sign-extend
    return i128(bits);
}

// Re-expresses raw r with `from_frac` fraction bits as a W-bit raw with `to_frac` fraction bits.
constexpr i128 convert(i128 r, int from_frac, int w, int to_frac, bool s, Quant q, Overflow o) {
    const int k = from_frac - to_frac;
    if (k >= 0) return fit(drop_bits(r, k, q), w, s, o);
    // Left shift by -k: check that r fits first, so that no bits are lost before fitting.
    const int up = -k;
    const i128 lo = raw_min(w, s), hi = raw_max(w, s);
    if (up >= 127 || r > (i128(std::numeric_limits<i128>::max()) >> up) ||
        r < (std::numeric_limits<i128>::min() >> up)) {
        if (r == 0) return 0;
        if (o == Overflow::Saturate) return r < 0 ? lo : hi;
        // Wrap: (r · 2^up) mod 2^W; the low bits are zero once up ≥ W.
        if (up >= w) return 0;
        return fit(i128(u128(r) << up), w, s, o);
    }
    return fit(r * (i128(1) << up), w, s, o);
}

// Raw of the nearest representable value (per q) to a finite double, with overflow mode o.
inline i128 from_double(double x, int w, int frac, bool s, Quant q, Overflow o) {
    if (x == 0.0) return 0;
    int e = 0;
    const double m = std::frexp(x, &e);                             // x = m · 2^e, 0.5 ≤ |m| < 1
    const auto mant = static_cast<std::int64_t>(std::ldexp(m, 53)); // exact: 53-bit integer
    // x = mant · 2^(e − 53); raw = x · 2^frac = mant · 2^(e − 53 + frac).
    return convert(i128(mant), 53 - e, w, frac, s, q, o);
}

template <int W, bool S>
using RawFor = std::conditional_t<(S ? W <= 64 : W <= 63), std::int64_t, i128>;

constexpr int max_i(int a, int b) {
    return a > b ? a : b;
}

// 2^e, exactly (|e| ≤ 1022).
constexpr double power_of_two(int e) {
    double r = 1;
    for (; e > 0; --e) r *= 2;
    for (; e < 0; ++e) r /= 2;
    return r;
}

} // namespace detail

template <int W, int I, Sign S = Sign::Signed, Quant Q = Quant::Trunc, Overflow O = Overflow::Wrap>
class Fixed {
    static_assert(W >= 1, "a fixed-point type needs at least one bit");
    static_assert(S == Sign::Signed ? W <= 128 : W <= 127,
                  "full-precision result wider than the 128-bit container");

public:
    static constexpr int width = W;         // total bits
    static constexpr int int_bits = I;      // bits above the binary point (sign included)
    static constexpr int frac_bits = W - I; // bits below the binary point; may be negative
    static constexpr bool is_signed = S == Sign::Signed;
    static constexpr Sign sign = S;
    static constexpr Quant quant = Q;
    static constexpr Overflow overflow = O;
    using Raw = detail::RawFor<W, is_signed>;

    static constexpr i128 raw_min = detail::raw_min(W, is_signed);
    static constexpr i128 raw_max = detail::raw_max(W, is_signed);

    constexpr Fixed() = default;

    // From a raw integer (in units of the LSB); Q does not apply, O does.
    static constexpr Fixed from_raw(i128 r) {
        Fixed f;
        f.raw_ = static_cast<Raw>(detail::fit(r, W, is_signed, O));
        return f;
    }
    // From an integer value.
    static constexpr Fixed from_int(std::int64_t v) {
        Fixed f;
        f.raw_ = static_cast<Raw>(detail::convert(i128(v), 0, W, frac_bits, is_signed, Q, O));
        return f;
    }
    // From a finite double, exactly rounded with Q; throws std::domain_error on NaN or ±inf.
    static Fixed from_double(double x) {
        if (!std::isfinite(x)) throw std::domain_error("non-finite value for a fixed-point number");
        Fixed f;
        f.raw_ = static_cast<Raw>(detail::from_double(x, W, frac_bits, is_signed, Q, O));
        return f;
    }

    // From any other fixed-point type: this type's Q and O apply.
    template <int W2, int I2, Sign S2, Quant Q2, Overflow O2>
    constexpr Fixed(const Fixed<W2, I2, S2, Q2, O2>& other) // NOLINT: implicit, like ac_fixed
        : raw_(static_cast<Raw>(
              detail::convert(i128(other.raw()), W2 - I2, W, frac_bits, is_signed, Q, O))) {}

    constexpr Raw raw() const { return raw_; }
    // The raw bits as an unsigned W-bit pattern (two's complement), for traces.
    constexpr u128 bits() const {
        const u128 mask = W >= 128 ? ~u128(0) : (u128(1) << W) - 1;
        return u128(i128(raw_)) & mask;
    }

    // Exact when W ≤ 53; otherwise rounded to nearest by the conversion of the raw integer.
    // (A product with the LSB, an exact power of two: the value std::ldexp gives.)
    double to_double() const { return static_cast<double>(raw_) * kLsb; }
    static constexpr double kLsb = detail::power_of_two(-frac_bits);

    // Number of leading zero bits within the W-bit pattern (W for zero). Unsigned types only:
    // the normalisation step of a reciprocal or a logarithm.
    constexpr int leading_zeros() const {
        static_assert(!is_signed, "leading_zeros is defined on unsigned formats");
        const u128 b = bits();
        const auto hi = static_cast<std::uint64_t>(b >> 64), lo = static_cast<std::uint64_t>(b);
        const int n128 = hi ? std::countl_zero(hi) : 64 + std::countl_zero(lo);
        return n128 - (128 - W);
    }

    // Exact shifts by a compile-time amount: only the binary point moves.
    template <int N>
    constexpr Fixed<W, I + N, S> shl() const {
        return Fixed<W, I + N, S>::from_raw(raw_);
    }
    template <int N>
    constexpr Fixed<W, I - N, S> shr() const {
        return Fixed<W, I - N, S>::from_raw(raw_);
    }
    // Shifts by a run-time amount n ≥ 0 within this format: O applies to a left shift, Q to a
    // right shift (a barrel shifter feeding a register of this format).
    constexpr Fixed shift_left(int n) const {
        return from_raw_converted(i128(raw_), frac_bits - n);
    }
    constexpr Fixed shift_right(int n) const {
        return from_raw_converted(i128(raw_), frac_bits + n);
    }
    // Keeps only the top `n` fraction bits (n ≤ frac_bits), quantised with Q; O applies if
    // rounding carries past the top. This is how a run-time precision knob narrows a value
    // inside its widest (compile-time) container.
    constexpr Fixed keep_frac(int n) const {
        const int k = frac_bits - n;
        if (k <= 0) return *this;
        const i128 r = detail::drop_bits(i128(raw_), k, Q);
        return from_raw_converted(r, frac_bits - k);
    }

    constexpr Fixed operator+() const { return *this; }
    constexpr Fixed<W + 1, I + 1, Sign::Signed> operator-() const {
        return Fixed<W + 1, I + 1, Sign::Signed>::from_raw(-i128(raw_));
    }

    static constexpr Fixed lowest() { return from_raw(raw_min); }
    static constexpr Fixed highest() { return from_raw(raw_max); }
    static constexpr Fixed lsb() { return from_raw(1); }

private:
    // Raw r with `frac` fraction bits, brought into this format with Q and O.
    static constexpr Fixed from_raw_converted(i128 r, int frac) {
        Fixed f;
        f.raw_ = static_cast<Raw>(detail::convert(r, frac, W, frac_bits, is_signed, Q, O));
        return f;
    }

    Raw raw_ = 0;
};

template <int W, int I, Quant Q = Quant::Trunc, Overflow O = Overflow::Wrap>
using SFixed = Fixed<W, I, Sign::Signed, Q, O>;
template <int W, int I, Quant Q = Quant::Trunc, Overflow O = Overflow::Wrap>
using UFixed = Fixed<W, I, Sign::Unsigned, Q, O>;

namespace detail {

template <typename T>
struct IsFixed : std::false_type {};
template <int W, int I, Sign S, Quant Q, Overflow O>
struct IsFixed<Fixed<W, I, S, Q, O>> : std::true_type {};

// Result formats (as ac_fixed's rt::plus, rt::minus and rt::mult).
template <typename A, typename B>
struct SumType {
    static constexpr bool s = A::is_signed || B::is_signed;
    static constexpr int f = max_i(A::frac_bits, B::frac_bits);
    static constexpr int i = max_i(A::int_bits + (!A::is_signed && B::is_signed),
                                   B::int_bits + (!B::is_signed && A::is_signed)) +
                             1;
    using type = Fixed<i + f, i, s ? Sign::Signed : Sign::Unsigned>;
    using difference = Fixed<i + f, i, Sign::Signed>; // a − b is always signed
};
template <typename A, typename B>
struct ProductType {
    static constexpr bool s = A::is_signed || B::is_signed;
    using type =
        Fixed<A::width + B::width, A::int_bits + B::int_bits, s ? Sign::Signed : Sign::Unsigned>;
};

// Raw of x aligned to f fraction bits (f ≥ x's frac_bits), exact.
template <typename X>
constexpr i128 aligned(const X& x, int f) {
    return i128(x.raw()) * (i128(1) << (f - X::frac_bits));
}

// Orders a · 2^-fa against b · 2^-fb exactly, for any fraction counts. Aligning both to the
// finer grid could overflow i128 (s64.0 against s64.100 needs a 164-bit shift), so the finer
// operand is floored onto the coarser grid instead, and its dropped bits break a tie.
constexpr std::strong_ordering compare_raw(i128 a, int fa, i128 b, int fb) {
    if (fa < fb) return 0 <=> compare_raw(b, fb, a, fa);
    const int k = fa - fb;
    const i128 fl = floor_shift(a, k); // floor(a / 2^k)
    if (fl != b) return fl <=> b;
    const u128 dropped = k >= 128 ? u128(a) : u128(a) & ((u128(1) << k) - 1);
    return dropped != 0 ? std::strong_ordering::greater : std::strong_ordering::equal;
}

} // namespace detail

template <typename A, typename B>
requires(detail::IsFixed<A>::value&& detail::IsFixed<B>::value) constexpr auto
operator+(const A& a, const B& b) {
    using R = typename detail::SumType<A, B>::type;
    return R::from_raw(detail::aligned(a, R::frac_bits) + detail::aligned(b, R::frac_bits));
}

template <typename A, typename B>
requires(detail::IsFixed<A>::value&& detail::IsFixed<B>::value) constexpr auto
operator-(const A& a, const B& b) {
    using R = typename detail::SumType<A, B>::difference;
    return R::from_raw(detail::aligned(a, R::frac_bits) - detail::aligned(b, R::frac_bits));
}

template <typename A, typename B>
requires(detail::IsFixed<A>::value&& detail::IsFixed<B>::value) constexpr auto
operator*(const A& a, const B& b) {
    using R = typename detail::ProductType<A, B>::type;
    // R's width (≤ 128, checked by Fixed) bounds |a·b| below 2^127: no i128 overflow.
    return R::from_raw(i128(a.raw()) * i128(b.raw()));
}

template <typename A, typename B>
requires(detail::IsFixed<A>::value&& detail::IsFixed<B>::value) constexpr std::strong_ordering
operator<=>(const A& a, const B& b) {
    return detail::compare_raw(i128(a.raw()), A::frac_bits, i128(b.raw()), B::frac_bits);
}

template <typename A, typename B>
requires(detail::IsFixed<A>::value&& detail::IsFixed<B>::value) constexpr bool
operator==(const A& a, const B& b) {
    return (a <=> b) == 0;
}

// "s16.8", "u0.8": signedness, integer bits, fraction bits; the notation of docs and traces.
template <typename X>
requires(detail::IsFixed<X>::value) std::string format_name() {
    return std::string(X::is_signed ? "s" : "u") + std::to_string(X::int_bits) + "." +
           std::to_string(X::frac_bits);
}

} // namespace texsim
