// Co-simulation of the RTL LOD stage (rtl/lod/texsim_lod.sv) with the model (docs/rtl.md),
// through the shared harness (rtl/tb/cosim_harness.hpp): the Verilated stage loaded with each
// plane lookup's LOD constants (texsim_lod_setup), every pixel (x, y) offered with the W the
// model's perspective stage gives it (texsim_numerators_at + texsim_perspective), each output
// compared with the model's LOD (texsim_lod) and each handshake cycle with the timing model's
// LOD stage. Traces: one stage lod.oOBJECT.BINDING per lookup with the fields of the model's
// lod stage (flags 4 bits wide: kNoW is bit 3). Waveforms: texsim.lod (the stage's input) and
// texsim.address (its output FIFO's consumer).
//
//   lod_cosim [--config FILE] [--seed N] [--max-report N] [--trace PREFIX] [--vcd PREFIX]
//             SCENE...
#include <memory>
#include <stdexcept>
#include <vector>

#include <verilated.h>

#include "Vtexsim_lod.h"
#include "cosim_harness.hpp"

namespace {

using texsim::rtl::bits;
using texsim::rtl::sign_extend;

// A pixel's input from the perspective stage.
struct WIn {
    std::int64_t w_mant;
    std::int32_t w_exp;
};

class LodRtl final : public texsim::rtl::StageRtl {
public:
    LodRtl(const texsim_lod_constants& c, std::vector<WIn> w, int width)
        : top_(std::make_unique<Vtexsim_lod>(context_.get())), w_(std::move(w)), width_(width) {
        top_->setup_k_plane = std::uint32_t(bits(c.k_plane_raw, 24));
        top_->setup_bias = std::uint16_t(bits(c.bias_raw, 13));
        top_->setup_min_lod = std::uint16_t(bits(c.min_lod_raw, 13));
        top_->setup_max_lod = std::uint16_t(bits(c.max_lod_raw, 13));
        top_->setup_inv_focal2 = c.inv_focal2_raw;
        top_->setup_inv_focal2_x = c.inv_focal2_x_raw;
        top_->setup_width = std::uint16_t(c.width);
        top_->setup_height = std::uint16_t(c.height);
        top_->setup_trilinear = c.trilinear;
        top_->setup_last_level = std::uint8_t(c.levels - 1);
        top_->in_valid = 0;
        top_->out_ready = 0;
        top_->rst_n = 0;
        top_->clk = 0;
        top_->eval();
        top_->clk = 1;
        top_->eval();
        top_->rst_n = 1;
    }
    ~LodRtl() override { top_->final(); }
    void drive(bool in_valid, std::uint64_t seq, bool out_ready) override {
        const WIn& w = w_[in_valid ? seq : 0];
        top_->clk = 0;
        top_->in_valid = in_valid;
        top_->in_x = std::uint32_t(seq % std::uint64_t(width_));
        top_->in_y = std::uint32_t(seq / std::uint64_t(width_));
        top_->in_w_mant = std::uint64_t(w.w_mant);
        top_->in_w_exp = std::uint32_t(w.w_exp);
        top_->out_ready = out_ready;
        top_->eval();
    }
    bool in_ready() const override { return top_->in_ready; }
    bool out_valid() const override { return top_->out_valid; }
    void outputs(std::int64_t* f) const override {
        f[0] = sign_extend(top_->out_lambda, 13);
        f[1] = top_->out_fine;
        f[2] = top_->out_coarse;
        f[3] = top_->out_gamma;
        f[4] = top_->out_flags;
    }
    void rise() override {
        top_->clk = 1;
        top_->eval();
    }

private:
    std::unique_ptr<VerilatedContext> context_ = std::make_unique<VerilatedContext>();
    std::unique_ptr<Vtexsim_lod> top_;
    std::vector<WIn> w_; // per pixel, scanline order
    int width_;
};

class LodCosim final : public texsim::rtl::StageCosim {
public:
    const char* tool() const override { return "lod_cosim"; }
    const char* stage() const override { return "lod"; }
    const char* next_stage() const override { return "address"; }
    const char* trace_stage() const override { return "lod"; }
    texsim::timing::StageKind kind() const override { return texsim::timing::StageKind::Lod; }
    std::vector<texsim::rtl::Parameter> parameters() const override {
        return {{"lod.log2_table_bits", RTL_LOG2_TABLE_BITS},
                {"lod.log2_interpolate", RTL_LOG2_INTERPOLATE},
                {"lod.log2_frac_bits", RTL_LOG2_FRAC_BITS},
                {"lod.lambda_frac_bits", RTL_LAMBDA_FRAC_BITS},
                {"lod.distance", RTL_EXACT_DISTANCE},
                {"timing.mul_latency", RTL_MUL_LATENCY}};
    }
    std::vector<texsim::trace::FieldSpec> fields() const override {
        using texsim::trace::FieldSpec;
        return {FieldSpec{"lambda", 5, 8, true}, FieldSpec{"fine", 4, 0, false},
                FieldSpec{"coarse", 4, 0, false}, FieldSpec{"gamma", 0, 8, false},
                FieldSpec{"flags", 4, 0, false}};
    }
    std::vector<std::string> tallies() const override {
        return {"without W", "magnified", "clamped", "blended"};
    }
    std::unique_ptr<texsim::rtl::StageRtl>
    open(texsim_model* model, int object, texsim_binding binding, int width, int height) override {
        texsim_lod_constants c{};
        if (texsim_lod_setup(model, object, binding, &c) != TEXSIM_OK) return nullptr;
        // W at every pixel, from the model's perspective stage.
        std::vector<WIn> w;
        w.reserve(std::size_t(width) * std::size_t(height));
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                texsim_numerators num{};
                texsim_perspective_out p{};
                if (texsim_numerators_at(model, object, binding, x, y, &num) != TEXSIM_OK ||
                    texsim_perspective(model, object, binding, &num, &p) != TEXSIM_OK)
                    throw std::runtime_error(texsim_last_error());
                w.push_back({p.w_mant_raw, p.w_exp});
            }
        w_ = w;
        width_ = width;
        return std::make_unique<LodRtl>(c, std::move(w), width);
    }
    unsigned expected(texsim_model* model, int object, texsim_binding binding, int x, int y,
                      std::int64_t* f) override {
        const WIn& in = w_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
        texsim_lod_out want{};
        if (texsim_lod(model, object, binding, in.w_mant, in.w_exp, x, y, &want) != TEXSIM_OK)
            throw std::runtime_error(texsim_last_error());
        f[0] = want.lambda_raw;
        f[1] = want.fine;
        f[2] = want.coarse;
        f[3] = want.gamma_raw;
        f[4] = want.flags;
        return ((want.flags & 8) != 0 ? 1u : 0u) | ((want.flags & 1) != 0 ? 2u : 0u) |
               ((want.flags & 6) != 0 ? 4u : 0u) | (want.gamma_raw != 0 ? 8u : 0u);
    }

private:
    // The lookup last opened, the one the harness runs: W per pixel, the frame's width.
    std::vector<WIn> w_;
    int width_ = 1;
};

} // namespace

int main(int argc, char** argv) {
    LodCosim stage;
    return texsim::rtl::cosim_main(stage, argc, argv);
}
