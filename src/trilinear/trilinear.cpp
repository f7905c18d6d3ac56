// Trilinear blend (SPEC §4.4): the paper's seven lerps per channel with guard bits and one final
// rounding. Integer arithmetic only: the lerp works on the raw integers of the fixed-point
// formats named in trilinear.hpp (static_asserts below tie the two together).
#include "texsim/trilinear.hpp"

namespace texsim {
namespace {

static_assert(Blend::frac_bits == 8 && !Blend::is_signed, "Blend is the u8.8 container");
static_assert(BlendWeight::frac_bits == 8 && BlendWeight::int_bits == 0, "weights are u0.8");
constexpr int kProductFrac = Blend::frac_bits + BlendWeight::frac_bits; // a + w·(b − a): 16

Blend from_texel(std::uint8_t t) {
    return Blend::from_raw(std::int64_t(t) << Blend::frac_bits);
}

// One final rounding, half up, from the guard bits to 8 bits: ⌊x + 1/2⌋. x ≤ 255 on the
// guard grid, so the result never exceeds 255.
std::uint8_t round_to_8(Blend x) {
    return std::uint8_t((std::int32_t(x.raw()) + (1 << (Blend::frac_bits - 1))) >>
                        Blend::frac_bits);
}

} // namespace

TrilinearUnit::TrilinearUnit(const HardwareConfig& cfg)
    : guard_bits_(int(cfg.trilinear_guard_bits)) {}

Blend TrilinearUnit::lerp(Blend a, Blend b, BlendWeight w) const {
    // Exact: a·2^8 + w·(b − a) in units of 2^−16, 0 … 255·2^16 (fits int32). It lies between
    // a and b, so it is never negative and the shift below is a floor.
    const std::int32_t ar = std::int32_t(a.raw()), br = std::int32_t(b.raw());
    const std::int32_t exact = (ar << BlendWeight::frac_bits) + std::int32_t(w.raw()) * (br - ar);
    // Truncate (floor) to G fraction bits, kept in the u8.8 container.
    const int drop = kProductFrac - guard_bits_;
    return Blend::from_raw(std::int64_t(exact >> drop) << (Blend::frac_bits - guard_bits_));
}

TrilinearOut TrilinearUnit::nearest(const Quad& fine) const {
    TrilinearOut out;
    out.color = fine[0];
    for (int c = 0; c < 4; ++c) out.unrounded[std::size_t(c)] = from_texel(fine[0][std::size_t(c)]);
    return out;
}

namespace {

// An α lerp, exact: a·2^8 + α·(b − a) in units of 2^−8 is u8.8 with no bits lost (texels are
// integers, α has 8 fraction bits), 0 … 255·2^8.
Blend row_lerp(std::uint8_t a, std::uint8_t b, BlendWeight w) {
    const std::int32_t ar = a, br = b;
    return Blend::from_raw((ar << BlendWeight::frac_bits) + std::int32_t(w.raw()) * (br - ar));
}

} // namespace

TrilinearOut TrilinearUnit::bilinear(const Quad& q, BlendWeight a, BlendWeight b) const {
    TrilinearOut out;
    for (std::size_t c = 0; c < 4; ++c) {
        const Blend bottom = row_lerp(q[0][c], q[1][c], a);
        const Blend top = row_lerp(q[2][c], q[3][c], a);
        out.unrounded[c] = lerp(bottom, top, b);
        out.color[c] = round_to_8(out.unrounded[c]);
    }
    return out;
}

TrilinearOut TrilinearUnit::trilinear(const TrilinearIn& in) const {
    const TrilinearOut f = bilinear(in.fine, in.f_alpha, in.f_beta);
    const TrilinearOut c = bilinear(in.coarse, in.c_alpha, in.c_beta);
    TrilinearOut out;
    for (std::size_t k = 0; k < 4; ++k) {
        // f.unrounded already on the guard grid: γ = 0 gives it back exactly.
        out.unrounded[k] = lerp(f.unrounded[k], c.unrounded[k], in.gamma);
        out.color[k] = round_to_8(out.unrounded[k]);
    }
    return out;
}

std::array<double, 4> bilinear_golden(const Quad& q, double a, double b) {
    std::array<double, 4> r{};
    for (std::size_t c = 0; c < 4; ++c) {
        const double bottom = q[0][c] + a * (double(q[1][c]) - q[0][c]);
        const double top = q[2][c] + a * (double(q[3][c]) - q[2][c]);
        r[c] = bottom + b * (top - bottom);
    }
    return r;
}

std::array<double, 4> trilinear_golden(const Quad& fine, const Quad& coarse, double fa, double fb,
                                       double ca, double cb, double gamma) {
    const auto f = bilinear_golden(fine, fa, fb), c = bilinear_golden(coarse, ca, cb);
    std::array<double, 4> r{};
    for (std::size_t k = 0; k < 4; ++k) r[k] = f[k] + gamma * (c[k] - f[k]);
    return r;
}

} // namespace texsim
