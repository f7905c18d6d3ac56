// Contour texture stage, golden model in double (SPEC §4.5): the exact division and the
// paper's shift-add formula, on the same inputs as the bit-exact unit (stage-local).

#include <algorithm>
#include <cmath>

#include "texsim/contour.hpp"

namespace texsim {

namespace {
double clamp01(double x) {
    return std::clamp(x, 0.0, 1.0);
}
} // namespace

double contour_golden_exact(double t, double lambda) {
    if (lambda >= 0) return t;
    return clamp01((t - 0.5) / std::exp2(lambda) + 0.5);
}

double contour_golden_shift_add(double t, double lambda, ContourGammaReading reading) {
    if (lambda >= 0) return t;
    const double m = -lambda;
    const double n = std::floor(m), f = m - n; // n = ⌊−λ⌋, f = frac(−λ)
    const double g = reading == ContourGammaReading::Linear ? std::exp2(f) - 1 : f; // γ'
    const double shifted = std::ldexp(t - 0.5, static_cast<int>(n));
    return clamp01(shifted + g * shifted + 0.5);
}

std::array<double, 4> contour_golden_layers(double T, const Rgba8& inside, const Rgba8& outside) {
    std::array<double, 4> c{};
    for (std::size_t i = 0; i < c.size(); ++i)
        c[i] = outside[i] + T * (double(inside[i]) - double(outside[i]));
    return c;
}

} // namespace texsim
