// Co-simulation of the RTL address stage (rtl/address/texsim_address.sv) with the model
// (docs/rtl.md), through the shared harness (rtl/tb/cosim_harness.hpp): the Verilated stage
// loaded with each plane lookup's address constants (texsim_address_setup), every pixel (x, y)
// offered with the u, v the model's perspective stage gives it (texsim_numerators_at +
// texsim_perspective) and the levels and γ its LOD stage gives (texsim_lod), each output
// compared with the model's address stage (texsim_address: both levels of a trilinear lookup)
// and each handshake cycle with the timing model's address stage. Traces: one stage
// addr.oOBJECT.BINDING per lookup with the fields below (the model's addr trace stage's, plus
// the levels, indices and weights). Waveforms: texsim.address (the stage's input) and
// texsim.tag (its output FIFO's consumer).
//
//   address_cosim [--config FILE] [--seed N] [--max-report N] [--trace PREFIX] [--vcd PREFIX]
//                 SCENE...
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <verilated.h>

#include "Vtexsim_address.h"
#include "cosim_harness.hpp"
#include "stage_ports.hpp"

namespace {

using texsim::rtl::bits;
using texsim::rtl::sign_extend;

// A pixel's inputs from the perspective and LOD stages.
struct AddressIn {
    std::int32_t u_raw, v_raw;
    texsim_lod_out lod;
};

// One level's fields, in the order of level_fields() and of the model's texsim_level_address.
constexpr int kLevelFields = 20;

void level_fields(const std::string& l, std::vector<texsim::trace::FieldSpec>& f) {
    using texsim::trace::FieldSpec;
    f.push_back(FieldSpec{l + "level", 4, 0, false});
    for (const char* n : {"i0", "i1", "j0", "j1"}) f.push_back(FieldSpec{l + n, 16, 0, true});
    f.push_back(FieldSpec{l + "alpha", 0, 8, false});
    f.push_back(FieldSpec{l + "beta", 0, 8, false});
    for (const char* c : {"u", "v"}) {
        f.push_back(FieldSpec{l + "block" + c, 16, 0, true});
        f.push_back(FieldSpec{l + "local" + c, 3, 0, false});
        f.push_back(FieldSpec{l + "weight" + c, 0, 8, false});
        f.push_back(FieldSpec{l + "drop" + c, 22, 0, false});
    }
    for (int k = 0; k < 4; ++k)
        f.push_back(FieldSpec{l + "addr" + std::to_string(k), 32, 0, false});
    f.push_back(FieldSpec{l + "border", 4, 0, false});
}

void model_level(const texsim_level_address& a, std::int64_t* f) {
    int n = 0;
    f[n++] = a.level;
    f[n++] = a.i[0];
    f[n++] = a.i[1];
    f[n++] = a.j[0];
    f[n++] = a.j[1];
    f[n++] = a.alpha_raw;
    f[n++] = a.beta_raw;
    for (const texsim_coord_split* s : {&a.su, &a.sv}) {
        f[n++] = s->block;
        f[n++] = s->local;
        f[n++] = s->weight_raw;
        f[n++] = s->drop;
    }
    for (int k = 0; k < 4; ++k) f[n++] = a.addr[k];
    f[n++] = a.border_mask;
}

class AddressRtl final : public texsim::rtl::StageRtl {
public:
    AddressRtl(const texsim_address_constants& c, std::vector<AddressIn> in)
        : top_(std::make_unique<Vtexsim_address>(context_.get())), in_(std::move(in)) {
        texsim::rtl::load_address_setup(*top_, c);
        for (int l = 0; l < TEXSIM_MAX_LEVELS; ++l) top_->setup_block_base[l] = c.block_base[l];
        top_->setup_compressed = c.compressed;
        top_->setup_grid_du = c.grid_du;
        top_->setup_grid_dv = c.grid_dv;
        top_->setup_block16 = c.block_bytes == 16;
        texsim::rtl::reset(*top_);
    }
    ~AddressRtl() override { top_->final(); }
    void drive(bool in_valid, std::uint64_t seq, bool out_ready) override {
        const AddressIn& p = in_[in_valid ? seq : 0];
        top_->clk = 0;
        top_->in_valid = in_valid;
        texsim::rtl::drive_address_inputs(*top_, p.u_raw, p.v_raw, p.lod);
        top_->out_ready = out_ready;
        top_->eval();
    }
    bool in_ready() const override { return top_->in_ready; }
    bool out_valid() const override { return top_->out_valid; }
    void outputs(std::int64_t* f) const override {
        const Vtexsim_address& t = *top_;
        int n = 0;
        const auto level = [&](auto lvl, auto i0, auto i1, auto j0, auto j1, auto alpha, auto beta,
                               auto bu, auto lu, auto du, auto bv, auto lv, auto dv, auto a0,
                               auto a1, auto a2, auto a3, auto border) {
            f[n++] = lvl;
            f[n++] = sign_extend(i0, 16);
            f[n++] = sign_extend(i1, 16);
            f[n++] = sign_extend(j0, 16);
            f[n++] = sign_extend(j1, 16);
            f[n++] = alpha;
            f[n++] = beta;
            // The split's weight is α (β): the same wires.
            f[n++] = sign_extend(bu, 16);
            f[n++] = lu;
            f[n++] = alpha;
            f[n++] = du;
            f[n++] = sign_extend(bv, 16);
            f[n++] = lv;
            f[n++] = beta;
            f[n++] = dv;
            f[n++] = a0;
            f[n++] = a1;
            f[n++] = a2;
            f[n++] = a3;
            f[n++] = border;
        };
        level(t.out_f_level, t.out_f_i0, t.out_f_i1, t.out_f_j0, t.out_f_j1, t.out_f_alpha,
              t.out_f_beta, t.out_f_block_u, t.out_f_local_u, t.out_f_drop_u, t.out_f_block_v,
              t.out_f_local_v, t.out_f_drop_v, t.out_f_addr0, t.out_f_addr1, t.out_f_addr2,
              t.out_f_addr3, t.out_f_border);
        level(t.out_c_level, t.out_c_i0, t.out_c_i1, t.out_c_j0, t.out_c_j1, t.out_c_alpha,
              t.out_c_beta, t.out_c_block_u, t.out_c_local_u, t.out_c_drop_u, t.out_c_block_v,
              t.out_c_local_v, t.out_c_drop_v, t.out_c_addr0, t.out_c_addr1, t.out_c_addr2,
              t.out_c_addr3, t.out_c_border);
        f[n++] = t.out_two_levels;
    }
    void rise() override {
        top_->clk = 1;
        top_->eval();
    }

private:
    std::unique_ptr<VerilatedContext> context_ = std::make_unique<VerilatedContext>();
    std::unique_ptr<Vtexsim_address> top_;
    std::vector<AddressIn> in_; // per pixel, scanline order
};

class AddressCosim final : public texsim::rtl::StageCosim {
public:
    const char* tool() const override { return "address_cosim"; }
    const char* stage() const override { return "address"; }
    const char* next_stage() const override { return "tag"; }
    const char* trace_stage() const override { return "addr"; }
    std::vector<texsim::timing::StageKind> kinds() const override {
        return {texsim::timing::StageKind::Address};
    }
    const char* output_stage() const override { return "address"; }
    const char* parameters() const override { return RTL_PARAMETERS; }
    std::vector<texsim::trace::FieldSpec> fields() const override {
        std::vector<texsim::trace::FieldSpec> f;
        level_fields("f", f);
        level_fields("c", f);
        f.push_back(texsim::trace::FieldSpec{"two_levels", 1, 0, false});
        return f;
    }
    std::vector<std::string> tallies() const override {
        return {"two levels", "with border texels", "fine level > 0", "outside the level",
                "block-compressed"};
    }
    std::unique_ptr<texsim::rtl::StageRtl>
    open(texsim_model* model, int object, texsim_binding binding, int width, int height) override {
        texsim_address_constants c{};
        if (texsim_address_setup(model, object, binding, &c) != TEXSIM_OK) return nullptr;
        if (c.compressed && c.block_bytes != 8 && c.block_bytes != 16)
            throw std::runtime_error("object " + std::to_string(object) + " binding " +
                                     std::to_string(int(binding)) + ": a compressed block of " +
                                     std::to_string(int(c.block_bytes)) +
                                     " bytes (the RTL address stage forms 8 and 16)");
        // u, v and the LOD's levels at every pixel, from the model's perspective and LOD.
        std::vector<AddressIn> in;
        in.reserve(std::size_t(width) * std::size_t(height));
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const texsim::rtl::ModelFront front =
                    texsim::rtl::model_front(model, object, binding, x, y);
                in.push_back(AddressIn{front.persp.u_raw, front.persp.v_raw, front.lod});
            }
        in_ = in;
        width_ = width;
        constants_ = c;
        return std::make_unique<AddressRtl>(c, std::move(in));
    }
    unsigned expected(texsim_model* model, int object, texsim_binding binding, int x, int y,
                      std::int64_t* f) override {
        const AddressIn& in = in_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
        texsim_address_out want{};
        if (texsim_address(model, object, binding, in.u_raw, in.v_raw, &in.lod, &want) != TEXSIM_OK)
            throw std::runtime_error(texsim_last_error());
        model_level(want.fine, f);
        model_level(want.coarse, f + kLevelFields);
        f[2 * kLevelFields] = want.two_levels;
        // Coverage of the wrap modes: the fine level's ⌊s⌋ (in double, exact) outside the level,
        // where the wrap mode decides i0.
        const int level = want.fine.level;
        const double half = constants_.filter != 0 ? 0.5 : 0; // not nearest
        const double s_u = std::ldexp(in.u_raw / 256.0, -level) - half;
        const double s_v = std::ldexp(in.v_raw / 256.0, -level) - half;
        const double w = std::max(1, constants_.width >> level);
        const double h = std::max(1, constants_.height >> level);
        const bool outside = std::floor(s_u) < 0 || std::floor(s_u) >= w || std::floor(s_v) < 0 ||
                             std::floor(s_v) >= h;
        return (want.two_levels ? 1u : 0u) |
               ((want.fine.border_mask | want.coarse.border_mask) != 0 ? 2u : 0u) |
               (want.fine.level > 0 ? 4u : 0u) | (outside ? 8u : 0u) |
               (constants_.compressed ? 16u : 0u);
    }

private:
    // The lookup last opened, the one the harness runs: its inputs per pixel, the frame's width.
    std::vector<AddressIn> in_;
    int width_ = 1;
    texsim_address_constants constants_{};
};

} // namespace

int main(int argc, char** argv) {
    AddressCosim stage;
    return texsim::rtl::cosim_main(stage, argc, argv);
}
