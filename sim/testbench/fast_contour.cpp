#include "testbench/fast_contour.hpp"

#include <algorithm>

namespace texsim {

namespace {

// ⌊x / 2^k + 1/2⌋ for k ≥ 1 (round half up, as detail::drop_bits).
std::int64_t round_half_up(std::int64_t x, int k) {
    return (x + (std::int64_t(1) << (k - 1))) >> k;
}

constexpr std::int64_t kOne = std::int64_t(1) << 16; // 1.0 in ContourT (u1.16)

} // namespace

FastContour::FastContour(const HardwareConfig& cfg)
    : frac_bits_(int(cfg.contour_frac_bits)), guard_bits_(int(cfg.trilinear_guard_bits)) {}

std::int64_t FastContour::sharpen(std::uint16_t t, std::int32_t lambda) const {
    // ContourUnit::sharpen in raw integers; the comments name the Fixed formats it uses.
    const int drop_t = 8 - guard_bits_; // t/256 as u0.16, its 8 + G meaningful bits
    const std::int64_t tf = drop_t > 0 ? std::int64_t(t) >> drop_t << drop_t : std::int64_t(t);
    const int k16 = 16 - frac_bits_;   // ContourDelta, ContourT: 16 fraction bits
    std::int64_t d = tf - (kOne >> 1); // t − 0.5, s2.16
    if (k16 > 0) d = round_half_up(d, k16) << k16;
    if (lambda >= 0) {
        std::int64_t r = tf;
        if (k16 > 0) r = round_half_up(r, k16) << k16;
        return std::min(r, kOne);
    }
    const std::int64_t neg = -std::int64_t(lambda);                 // −λ, 8 fraction bits
    const int n = int((neg >> 8) & 31);                             // ShiftCount: ⌊−λ⌋
    const std::int64_t g = neg & 255;                               // ContourGamma: frac(−λ)
    constexpr std::int64_t kDeltaMax = (std::int64_t(1) << 17) - 1; // s2.16 saturation
    const std::int64_t shifted = std::clamp(d * (std::int64_t(1) << n), -kDeltaMax - 1, kDeltaMax);
    // D + γ'·D + 0.5 in s4.24, rounded half up to frac_bits, into u1.16 saturating.
    std::int64_t sum = shifted * 256 + g * shifted + (std::int64_t(1) << 23);
    const int k24 = 24 - frac_bits_;
    sum = round_half_up(sum, k24) << k24;
    const std::int64_t tt = std::clamp<std::int64_t>(sum >> 8, 0, (std::int64_t(1) << 17) - 1);
    return std::min(tt, kOne);
}

Rgba8 FastContour::color(std::uint16_t t, std::int32_t lambda, const Rgba8& inside,
                         const Rgba8& outside) const {
    // ContourUnit::blend_layers: the weight round(T·256) in u1.8, one rounding per channel.
    const std::int64_t w = std::min<std::int64_t>(round_half_up(sharpen(t, lambda), 8), 511);
    Rgba8 c{};
    for (std::size_t i = 0; i < c.size(); ++i) {
        const std::int64_t a = outside[i], b = inside[i];
        const std::int64_t step = std::clamp<std::int64_t>((w * (b - a) + 128) >> 8, -512, 511);
        c[i] = std::uint8_t(std::clamp<std::int64_t>(a + step, 0, 255));
    }
    return c;
}

} // namespace texsim
