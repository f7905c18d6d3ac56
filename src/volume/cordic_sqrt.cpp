// CORDIC atan2 (vectoring mode) and digit-recurrence square root (SPEC §4.6): the two
// iterative units of the angular mappings. Integer arithmetic only; the arctangent ROM is
// filled once at construction (setup, double).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include "texsim/volume.hpp"

namespace texsim {
namespace {

std::uint64_t magnitude(std::int64_t v) {
    return v < 0 ? std::uint64_t(0) - std::uint64_t(v) : std::uint64_t(v);
}

// v · 2^shift for shift ≥ 0 (exact, no overflow for the bounded inputs), ⌊v / 2^−shift⌋ else.
std::int64_t scale_pow2(std::int64_t v, int shift) {
    return shift >= 0 ? v * (std::int64_t(1) << shift) : v >> -shift;
}

} // namespace

CordicAtan2::CordicAtan2(int iterations, int angle_frac_bits)
    : accum_frac_(angle_frac_bits + kCordicGuardBits) {
    if (iterations < 1 || iterations > 40 || angle_frac_bits < 1 || angle_frac_bits > 30)
        throw std::invalid_argument("CORDIC: iterations 1…40, angle bits 1…30");
    table_.reserve(std::size_t(iterations));
    for (int i = 0; i < iterations; ++i) {
        const double turns = std::atan(std::ldexp(1.0, -i)) / (2 * std::numbers::pi);
        table_.push_back(std::llround(std::ldexp(turns, accum_frac_)));
    }
}

CordicAngle CordicAtan2::atan2_turns(std::int64_t y, std::int64_t x) const {
    const std::int64_t half_turn = std::int64_t(1) << (accum_frac_ - 1);
    const std::int64_t quarter_turn = half_turn >> 1;
    // Zero detect: the pole and the four half axes are exact.
    if (x == 0 && y == 0) return {0, true};
    if (y == 0) return {x > 0 ? 0 : half_turn, false};
    if (x == 0) return {y > 0 ? quarter_turn : -quarter_turn, false};

    // Normalise: the larger magnitude's leading one at bit P − 1, P = A + guard. The angle is
    // scale invariant; tiny inputs get the full register width, large ones are floored.
    const int p = accum_frac_;
    const int lead = std::bit_width(std::max(magnitude(x), magnitude(y)));
    std::int64_t xr = scale_pow2(x, p - lead), yr = scale_pow2(y, p - lead);

    // Into the right half plane: rotating by ±1/2 turn negates both (exact).
    std::int64_t z = 0;
    if (xr < 0) {
        z = y > 0 ? half_turn : -half_turn;
        xr = -xr;
        yr = -yr;
    }
    // Vectoring: drive y to 0; z accumulates the angle turned. |x|, |y| stay below
    // 2^P · √2 · 1.647 < 2^(P+2). Each step's direction is y's sign, taken as a mask (0 or −1)
    // that negates the step's terms: no branch, whose direction a CPU cannot predict.
    for (int i = 0; i < int(table_.size()); ++i) {
        const std::int64_t xs = xr >> i, ys = yr >> i;
        const std::int64_t down = yr >> 63; // −1 where y < 0: rotate the other way
        xr += (ys ^ down) - down;
        yr -= (xs ^ down) - down;
        z += (table_[std::size_t(i)] ^ down) - down;
    }
    return {z, false};
}

SqrtResult sqrt_digit_recurrence(std::uint64_t n, int steps) {
    if (steps < 1 || steps > 32) throw std::invalid_argument("sqrt: 1…32 steps");
    if (steps < 32 && (n >> (2 * steps)) != 0)
        throw std::invalid_argument("sqrt: radicand wider than 2·steps bits");
    // The hardware's restoring recurrence (per step bring down two radicand bits, try the digit
    // 1 by subtracting 4·root + 1, keep it if the partial remainder stays non-negative) ends
    // with root = ⌊√n⌋ and rem = n − root², for any n < 4^steps: its steps are not outputs, so
    // the model computes that result directly. The double square root is only a first guess
    // (within one of ⌊√n⌋ for every 64-bit n); the integer corrections make it exact.
    using u128 = unsigned __int128;
    std::uint64_t root = std::min<std::uint64_t>(std::uint64_t(std::sqrt(double(n))), 0xffffffffu);
    while (u128(root) * root > n) --root;
    while (root < 0xffffffffu && u128(root + 1) * (root + 1) <= n) ++root;
    const std::uint64_t rem = n - root * root;
    return {root, rem};
}

std::uint64_t sqrt_rounded(std::uint64_t n, int steps) {
    const SqrtResult r = sqrt_digit_recurrence(n, steps);
    // √n > root + 1/2 ⇔ n > root² + root + 1/4 ⇔ remainder ≥ root + 1.
    return r.root + (r.remainder > r.root ? 1 : 0);
}

} // namespace texsim
