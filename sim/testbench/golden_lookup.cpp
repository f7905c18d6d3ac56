#include "testbench/golden_lookup.hpp"

#include "texsim/trilinear.hpp"

namespace texsim {

std::array<double, 4> golden_level(const AddressSetup& address, const MipChain& chain,
                                   const TextureBinding& binding, double u, double v, int level) {
    const AddressGolden a = address_golden(address, u, v, level);
    const MipLevel& l = chain.levels[level];
    Quad q;
    for (int k = 0; k < 4; ++k) {
        const std::int32_t i = wrap_index(binding.wrap_s, a.i[k & 1], l.width);
        const std::int32_t j = wrap_index(binding.wrap_t, a.j[k >> 1], l.height);
        q[k] = (i < 0 || j < 0) ? binding.border : l.at(i, j);
    }
    if (binding.filter == Filter::Nearest) return to_double(q[0]);
    return bilinear_golden(q, a.alpha, a.beta);
}

} // namespace texsim
