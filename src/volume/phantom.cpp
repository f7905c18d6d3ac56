// The 3D Shepp–Logan head phantom (Kak & Slaney, "Principles of Computerized Tomographic
// Imaging", IEEE Press 1988, §3.5 p. 102 table; Yu, Ye & Wang 2004 contrast variant). Setup
// code: double arithmetic without libm (the rotation cosines are table constants), so the
// voxels are the same on every compiler and optimisation level.
#include <algorithm>
#include <cmath>

#include "texsim/volume_texture.hpp"

namespace texsim {
namespace {

constexpr double kCos72 = 0.30901699437494742, kSin72 = 0.95105651629515357;

// a, b, c, x0, y0, z0, φ, cos φ, sin φ, densities in hundredths: Kak–Slaney, Yu–Ye–Wang.
constexpr std::array<PhantomEllipsoid, 10> kTable{{
    {0.6900, 0.920, 0.900, 0.00, 0.000, 0.000, 0, 1, 0, 200, 100}, // skull
    {0.6624, 0.874, 0.880, 0.00, 0.000, 0.000, 0, 1, 0, -98, -80}, // brain
    {0.4100, 0.160, 0.210, -0.22, 0.000, -0.250, 108, -kCos72, kSin72, -2, -20},
    {0.3100, 0.110, 0.220, 0.22, 0.000, -0.250, 72, kCos72, kSin72, -2, -20},
    {0.2100, 0.250, 0.500, 0.00, 0.350, -0.250, 0, 1, 0, 2, 20},
    {0.0460, 0.046, 0.046, 0.00, 0.100, -0.250, 0, 1, 0, 2, 20},
    {0.0460, 0.023, 0.020, -0.08, -0.650, -0.250, 0, 1, 0, 1, 10},
    {0.0460, 0.023, 0.020, 0.06, -0.650, -0.250, 90, 0, 1, 1, 10},
    {0.0560, 0.040, 0.100, 0.06, -0.105, 0.625, 90, 0, 1, 2, 20},
    {0.0560, 0.056, 0.100, 0.00, 0.100, 0.625, 0, 1, 0, -2, -20},
}};

} // namespace

const std::array<PhantomEllipsoid, 10>& shepp_logan_3d_table() {
    return kTable;
}

namespace {

// The density in hundredths (an exact integer sum, independent of the summation order).
int density_centi(double x, double y, double z, PhantomDensities d) {
    int sum = 0;
    for (const PhantomEllipsoid& e : kTable) {
        const double dx = x - e.x0, dy = y - e.y0, dz = z - e.z0;
        // Into the ellipsoid's frame: rotate by −φ about Z.
        const double xr = (dx * e.cos_phi + dy * e.sin_phi) / e.a;
        const double yr = (dy * e.cos_phi - dx * e.sin_phi) / e.b;
        const double zr = dz / e.c;
        if (xr * xr + yr * yr + zr * zr <= 1)
            sum += d == PhantomDensities::KakSlaney ? e.kak_slaney_centi : e.yu_ye_wang_centi;
    }
    return sum;
}

} // namespace

double shepp_logan_3d_density(double x, double y, double z, PhantomDensities d) {
    return density_centi(x, y, z, d) / 100.0;
}

Volume make_shepp_logan_3d(int nx, int ny, int nz, PhantomDensities d) {
    Volume v(nx, ny, nz);
    const int top = d == PhantomDensities::KakSlaney ? 200 : 100;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const double x = -1 + (2.0 * i + 1) / nx, y = -1 + (2.0 * j + 1) / ny,
                             z = -1 + (2.0 * k + 1) / nz;
                const int centi = std::clamp(density_centi(x, y, z, d), 0, top);
                const auto byte = std::uint8_t((2 * 255 * centi + top) / (2 * top)); // half up
                v.at(i, j, k) = {byte, byte, byte, byte};
            }
    return v;
}

} // namespace texsim
