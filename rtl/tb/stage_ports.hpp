// What the stage co-simulations share about their Verilated ports and the model's side
// (docs/rtl.md): the model's front stages for a lookup's pixel; loading a lookup's perspective
// rows, LOD and address constants and the address stage's inputs into any top that has the
// stage's ports (a stage alone, or chained), its reset, reading the LOD's outputs, and the
// LOD's fields, tallies and model outputs. Templates over the Verilated top: each build's
// class differs, its port names do not.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cosim_harness.hpp"
#include "texsim/texsim.h"
#include "texsim/trace.hpp"

namespace texsim::rtl {

// The plane's rows u, v, w (COEF_BITS wide), their exponents and the scale.
template <class Top>
void load_plane(Top& top, const texsim_perspective_plane& plane, int coef_bits) {
    top.plane_a_u = bits(plane.a[0], coef_bits);
    top.plane_b_u = bits(plane.b[0], coef_bits);
    top.plane_c_u = bits(plane.c[0], coef_bits);
    top.plane_a_v = bits(plane.a[1], coef_bits);
    top.plane_b_v = bits(plane.b[1], coef_bits);
    top.plane_c_v = bits(plane.c[1], coef_bits);
    top.plane_a_w = bits(plane.a[2], coef_bits);
    top.plane_b_w = bits(plane.b[2], coef_bits);
    top.plane_c_w = bits(plane.c[2], coef_bits);
    top.plane_exp_u = std::uint16_t(plane.exp[0]);
    top.plane_exp_v = std::uint16_t(plane.exp[1]);
    top.plane_exp_w = std::uint16_t(plane.exp[2]);
    top.plane_scale_exp = std::uint16_t(plane.scale_exp);
}

// The LOD's constants (raw, in the ports' widths).
template <class Top>
void load_lod_constants(Top& top, const texsim_lod_constants& c) {
    top.setup_k_plane = std::uint32_t(bits(c.k_plane_raw, 24));
    top.setup_bias = std::uint16_t(bits(c.bias_raw, 13));
    top.setup_min_lod = std::uint16_t(bits(c.min_lod_raw, 13));
    top.setup_max_lod = std::uint16_t(bits(c.max_lod_raw, 13));
    top.setup_inv_focal2 = c.inv_focal2_raw;
    top.setup_inv_focal2_x = c.inv_focal2_x_raw;
    top.setup_width = std::uint16_t(c.width);
    top.setup_height = std::uint16_t(c.height);
    top.setup_trilinear = c.trilinear;
    top.setup_last_level = std::uint8_t(c.levels - 1);
}

// A C API call's status as an exception with the model's message.
void throw_on_error(texsim_status s);

// What the model's perspective and LOD stages give a lookup at pixel (x, y) (texsim_numerators_at,
// texsim_perspective, texsim_lod): the inputs of the stages after them.
struct ModelFront {
    texsim_perspective_out persp;
    texsim_lod_out lod;
};
ModelFront model_front(texsim_model* model, int object, texsim_binding binding, int x, int y);

// The address stage's pixel inputs: u, v (s16.8) and the LOD's levels and γ.
template <class Top>
void drive_address_inputs(Top& top, std::int32_t u_raw, std::int32_t v_raw,
                          const texsim_lod_out& lod) {
    top.in_u = std::uint32_t(bits(u_raw, 24));
    top.in_v = std::uint32_t(bits(v_raw, 24));
    top.in_fine = lod.fine;
    top.in_coarse = lod.coarse;
    top.in_gamma = std::uint8_t(lod.gamma_raw);
}

// The address stage's constants of a lookup (texsim_address_setup), uncompressed part: the
// level sizes, wraps, filter, levels and each region's base and pitch.
template <class Top>
void load_address_setup(Top& top, const texsim_address_constants& c) {
    top.setup_width = std::uint16_t(c.width);
    top.setup_height = std::uint16_t(c.height);
    top.setup_wrap_s = c.wrap_s;
    top.setup_wrap_t = c.wrap_t;
    top.setup_masked_s = c.masked_s;
    top.setup_masked_t = c.masked_t;
    top.setup_filter = c.filter;
    top.setup_last_level = std::uint8_t(c.levels - 1);
    for (int r = 0; r < TEXSIM_MAX_LEVELS; ++r) {
        top.setup_region_base[r] = c.region_base[r];
        top.setup_row_pitch[r] = c.row_pitch[r];
    }
}

// One clock edge with reset asserted and nothing offered or taken, then reset released.
template <class Top>
void reset(Top& top) {
    top.in_valid = 0;
    top.out_ready = 0;
    top.rst_n = 0;
    top.clk = 0;
    top.eval();
    top.clk = 1;
    top.eval();
    top.rst_n = 1;
}

// The LOD's outputs in lod_fields()'s order.
template <class Top>
void read_lod_outputs(const Top& top, std::int64_t* f) {
    f[0] = sign_extend(top.out_lambda, 13);
    f[1] = top.out_fine;
    f[2] = top.out_coarse;
    f[3] = top.out_gamma;
    f[4] = top.out_flags;
}

// The LOD's output fields: those of the model's lod trace stage, flags 4 bits wide (kNoW is 8).
std::vector<trace::FieldSpec> lod_fields();
// The hard cases its outputs are counted under, and the model's outputs for W at pixel (x, y)
// (texsim_lod) with the tallies they count under.
std::vector<std::string> lod_tallies();
unsigned lod_expected(texsim_model* model, int object, texsim_binding binding, std::int64_t w_mant,
                      std::int32_t w_exp, int x, int y, std::int64_t* f);

} // namespace texsim::rtl
