#include "unit/golden_lookup.hpp"

#include "texsim/trilinear.hpp"

namespace texsim {

std::array<double, 4> golden_level(const AddressSetup& address, const MipChain& chain,
                                   const TextureBinding& binding, double u, double v, int level) {
    const AddressGolden a = address_golden(address, u, v, level);
    QuadD q;
    // The golden address's indices are wrapped already (inside the level, or −1 for the
    // border); a compressed texture's texels by its golden decoder.
    for (std::size_t k = 0; k < 4; ++k) {
        const std::int64_t i = a.i[k & 1], j = a.j[k >> 1];
        q[k] = (i < 0 || j < 0) ? to_double(binding.border)
                                : texel_golden(chain, level, int(i), int(j));
    }
    if (binding.filter == Filter::Nearest) return q[0];
    return bilinear_golden(q, a.alpha, a.beta);
}

} // namespace texsim
