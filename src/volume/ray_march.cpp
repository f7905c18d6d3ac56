// Ray marching through a scalar volume (SPEC §4.6 object-arrays): sample positions by forward
// differences, 8-voxel interpolation of the scalar, transfer function, front-to-back
// compositing in u8.8 with early termination. Integer arithmetic only outside the goldens.
#include <algorithm>
#include <stdexcept>

#include "texsim/volume_texture.hpp"

namespace texsim {
namespace {

constexpr std::int32_t kFull = 255 * 256; // alpha 1 in u8.8

// ⌊a / b⌋ for b > 0.
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}
// round(a / b), half up, for a ≥ 0, b > 0.
std::int64_t div_round(std::int64_t a, std::int64_t b) {
    return (2 * a + b) / (2 * b);
}

struct DoubleComposite {
    std::array<double, 4> premultiplied{}; // 0 … 1
    bool terminated = false;
};
constexpr double kOpaqueFraction = double(kCompositeOpaque) / kFull;

void composite_golden_step(DoubleComposite& s, const std::array<double, 4>& sample) {
    if (s.terminated) return;
    const double t = 1 - s.premultiplied[3], a = sample[3] / 255;
    for (std::size_t c = 0; c < 3; ++c) s.premultiplied[c] += t * a * sample[c] / 255;
    s.premultiplied[3] += t * a;
    s.terminated = s.premultiplied[3] >= kOpaqueFraction;
}

std::array<double, 4> composite_golden_finish(const DoubleComposite& s, const Rgba8& bg) {
    const double t = 1 - s.premultiplied[3];
    std::array<double, 4> out{};
    for (std::size_t c = 0; c < 4; ++c) out[c] = 255 * (s.premultiplied[c] + t * bg[c] / 255);
    return out;
}

} // namespace

void composite_step(CompositeState& s, const Rgba8& sample) {
    if (s.terminated) return;
    // T·a < 2^24; T·a·c < 2^32: int64.
    const std::int64_t t = kFull - s.premultiplied[3];
    const std::int64_t w = t * sample[3];
    for (std::size_t c = 0; c < 3; ++c)
        s.premultiplied[c] += std::int32_t(div_round(w * sample[c], 255 * 255));
    // round(T·a/255) ≤ T: A never passes 255·256, and C ≤ A (round is monotonic, c ≤ 255).
    s.premultiplied[3] += std::int32_t(div_round(w, 255));
    s.terminated = s.premultiplied[3] >= kCompositeOpaque;
}

Rgba8 composite_finish(const CompositeState& s, const Rgba8& background) {
    const std::int64_t t = kFull - s.premultiplied[3];
    Rgba8 out{};
    for (std::size_t c = 0; c < 4; ++c) {
        // C + round(T·bg/255) ≤ A + T = 255·256: the 8-bit result never exceeds 255.
        const std::int64_t v = s.premultiplied[c] + div_round(t * background[c], 255);
        out[c] = std::uint8_t(std::min<std::int64_t>((v + 128) >> 8, 255));
    }
    return out;
}

std::array<double, 4> composite_golden(const std::vector<Rgba8>& samples, const Rgba8& background) {
    DoubleComposite s;
    for (const Rgba8& x : samples)
        composite_golden_step(s, {double(x[0]), double(x[1]), double(x[2]), double(x[3])});
    return composite_golden_finish(s, background);
}

RayMarchOut RayMarcher::march(const Volume& scalar, const TransferFunction& tf,
                              const RayMarchIn& in) const {
    if (in.steps < 1 || in.steps > 65536) throw std::invalid_argument("ray march: 1…65536 steps");
    // Per-ray setup: the step on the 24-bit grid, rounded half up (|exit − entry| < 2^28).
    std::array<std::int64_t, 3> pos{}, step{};
    for (std::size_t k = 0; k < 3; ++k) {
        const std::int64_t delta = std::int64_t(in.exit[k].raw()) - std::int64_t(in.entry[k].raw());
        step[k] = floor_div(2 * delta + in.steps, 2 * std::int64_t(in.steps));
        pos[k] = std::int64_t(in.entry[k].raw()) + (step[k] >> 1);
    }
    RayMarchOut out;
    CompositeState state;
    for (int i = 0; i < in.steps && !state.terminated; ++i) {
        const std::array<MappedCoord, 3> p{MappedCoord::from_raw(pos[0]),
                                           MappedCoord::from_raw(pos[1]),
                                           MappedCoord::from_raw(pos[2])};
        const VolumeSampleOut s = sampler_.sample(scalar, p, in.wrap);
        const Rgba8 classified = tf.lookup(s.unrounded[0]);
        composite_step(state, classified);
        out.classified.push_back(classified);
        ++out.samples;
        for (std::size_t k = 0; k < 3; ++k) pos[k] += step[k];
    }
    out.color = composite_finish(state, in.background);
    return out;
}

std::array<double, 4> ray_march_golden(const Volume& scalar, const TransferFunction& tf,
                                       const std::array<double, 3>& entry,
                                       const std::array<double, 3>& exit, int steps,
                                       const Rgba8& background,
                                       const std::array<VolumeWrap, 3>& wrap) {
    DoubleComposite s;
    for (int i = 0; i < steps && !s.terminated; ++i) {
        const double t = (i + 0.5) / steps;
        std::array<double, 3> p{};
        for (std::size_t k = 0; k < 3; ++k) p[k] = entry[k] + t * (exit[k] - entry[k]);
        const double value = volume_sample_golden(scalar, p, wrap)[0];
        composite_golden_step(s, transfer_lookup_golden(tf, value));
    }
    return composite_golden_finish(s, background);
}

} // namespace texsim
