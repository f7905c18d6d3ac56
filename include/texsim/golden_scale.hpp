// x·2^e for the goldens' double formulas: the value std::ldexp(x, e) returns, without its call
// (a library call into scalbn: 7 % of a frame's time with the goldens, plane_checker).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace texsim::detail {

// Equal to std::ldexp(x, e) for every x (finite, infinite, NaN) and e. When 2^e is a normal
// double (−1022 ≤ e ≤ 1023) the product x·2^e is one multiplication by an exact power of two,
// correctly rounded (exact unless it leaves the normal range), which is also what ldexp returns;
// any other e takes std::ldexp itself.
inline double ldexp_by_multiply(double x, int e) {
    if (e < -1022 || e > 1023) return std::ldexp(x, e);
    return x * std::bit_cast<double>(std::uint64_t(e + 1023) << 52);
}

} // namespace texsim::detail
