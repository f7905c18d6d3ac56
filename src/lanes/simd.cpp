// The SIMD target: which of the compiled Highway targets the lane code runs on.
// clang-format off: foreach_target.h re-includes this file once per target, so it comes first.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "lanes/simd.cpp"
#include "hwy/foreach_target.h" // IWYU pragma: keep
#include "hwy/highway.h"
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

std::int64_t this_target() {
    return HWY_TARGET;
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "texsim/error.hpp"
#include "texsim/simd.hpp"

namespace texsim {

HWY_EXPORT(this_target);

namespace {

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// The compiled targets this CPU has, best first (without any forcing).
std::vector<std::int64_t> available() {
    std::vector<std::int64_t> out;
    const std::int64_t cpu = hwy::SupportedTargets();
    for (std::int64_t t = HWY_TARGETS & cpu; t != 0; t &= t - 1) out.push_back(t & -t);
    return out; // lower bits are better targets in Highway's numbering
}

std::int64_t forced_target = 0;

} // namespace

std::string simd_target() {
    return hwy::TargetName(HWY_DYNAMIC_DISPATCH(this_target)());
}

std::vector<std::string> simd_targets() {
    const std::int64_t saved = forced_target;
    hwy::SetSupportedTargetsForTest(0); // the CPU's own list
    std::vector<std::string> names;
    for (std::int64_t t : available()) names.push_back(hwy::TargetName(t));
    hwy::SetSupportedTargetsForTest(saved);
    return names;
}

std::string simd_target_list() {
    std::string s;
    for (const std::string& n : simd_targets()) s += (s.empty() ? "" : ", ") + n;
    return s;
}

void force_simd_target(const std::string& name) {
    if (name.empty()) {
        forced_target = 0;
        hwy::SetSupportedTargetsForTest(0);
        return;
    }
    const std::string want = upper(name) == "AVX512" ? "AVX3" : upper(name);
    hwy::SetSupportedTargetsForTest(0);
    std::string known;
    for (std::int64_t t : available()) {
        if (hwy::TargetName(t) == want) {
            forced_target = t;
            hwy::SetSupportedTargetsForTest(t);
            return;
        }
        known += std::string(known.empty() ? "" : ", ") + hwy::TargetName(t);
    }
    if (forced_target != 0) hwy::SetSupportedTargetsForTest(forced_target);
    throw InputError("SIMD target '" + name + "'",
                     "not available on this CPU and binary (it has " + known + ")");
}

void apply_simd_environment() {
    if (const char* v = std::getenv("TEXSIM_SIMD"); v && *v) {
        try {
            force_simd_target(v);
        } catch (const InputError& e) {
            throw InputError("environment TEXSIM_SIMD", e.what());
        }
    }
}

} // namespace texsim
#endif // HWY_ONCE
