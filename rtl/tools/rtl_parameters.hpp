// The RTL's knob parameters (rtl/, docs/rtl.md): which hardware knob each module parameter
// stands for. One table for rtl_roms (the Yosys parameters of a configuration) and the
// co-simulation harness (which refuses a build whose parameters differ from the model's knobs).
#pragma once

#include <span>
#include <string_view>

namespace texsim::rtl {

struct KnobParameter {
    const char* name; // the module's parameter
    const char* knob; // the knob it stands for (docs/configuration.md)
};

// rtl/perspective/texsim_perspective.sv
inline constexpr KnobParameter kPerspectiveParameters[] = {
    {"COEF_BITS", "persp.coef_bits"},
    {"SEED_INDEX_BITS", "persp.seed_index_bits"},
    {"SEED_BITS", "persp.seed_bits"},
    {"NEWTON_STEPS", "persp.newton_steps"},
    {"RECIP_FRAC_BITS", "persp.recip_frac_bits"},
    {"UV_FRAC_BITS", "persp.uv_frac_bits"},
    {"MUL_LATENCY", "timing.mul_latency"}};
// rtl/lod/texsim_lod.sv
inline constexpr KnobParameter kLodParameters[] = {
    {"LOG2_TABLE_BITS", "lod.log2_table_bits"}, {"LOG2_INTERPOLATE", "lod.log2_interpolate"},
    {"LOG2_FRAC_BITS", "lod.log2_frac_bits"},   {"LAMBDA_FRAC_BITS", "lod.lambda_frac_bits"},
    {"EXACT_DISTANCE", "lod.distance"},         {"MUL_LATENCY", "timing.mul_latency"}};
// rtl/trilinear/texsim_trilinear.sv
inline constexpr KnobParameter kTrilinearParameters[] = {
    {"GUARD_BITS", "trilinear.guard_bits"},
    {"SUBTEXEL_BITS", "address.subtexel_bits"},
    {"GAMMA_BITS", "lod.lambda_frac_bits"},
    {"FILTER_LATENCY", "timing.filter_latency"},
    {"BILINEAR_UNITS", "timing.bilinear_units"}};
// rtl/address/texsim_address.sv
inline constexpr KnobParameter kAddressParameters[] = {
    {"SUBTEXEL_BITS", "address.subtexel_bits"},
    {"LAYOUT", "address.layout"},
    {"ADDRESS_LATENCY", "timing.address_latency"}};
// rtl/contour/texsim_contour.sv
inline constexpr KnobParameter kContourParameters[] = {{"FRAC_BITS", "contour.frac_bits"},
                                                       {"GUARD_BITS", "trilinear.guard_bits"},
                                                       {"GAMMA_READING", "contour.gamma"},
                                                       {"MUL_LATENCY", "timing.mul_latency"}};
// rtl/common/texsim_fifo.sv, as the chains instantiate it
inline constexpr KnobParameter kFifoParameters[] = {{"FIFO_DEPTH", "timing.fifo_depth"}};
// rtl/chain/texsim_addr_filter.sv: its fragment FIFO and its read stage's cycles
inline constexpr KnobParameter kMemoryParameters[] = {{"FRAGMENT_FIFO", "timing.fragment_fifo"},
                                                      {"LINE_BYTES", "cache.line_bytes"},
                                                      {"CACHE_PORTS", "cache.ports"}};

// The knob parameter `name` of any module stands for, or null.
inline const char* knob_of(std::string_view name) {
    for (std::span<const KnobParameter> table :
         {std::span<const KnobParameter>(kPerspectiveParameters),
          std::span<const KnobParameter>(kLodParameters),
          std::span<const KnobParameter>(kTrilinearParameters),
          std::span<const KnobParameter>(kAddressParameters),
          std::span<const KnobParameter>(kContourParameters),
          std::span<const KnobParameter>(kFifoParameters),
          std::span<const KnobParameter>(kMemoryParameters)})
        for (const KnobParameter& p : table)
            if (name == p.name) return p.knob;
    return nullptr;
}

} // namespace texsim::rtl
