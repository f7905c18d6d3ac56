// Co-simulation of the RTL perspective stage (rtl/perspective/texsim_perspective.sv) with the
// model (docs/rtl.md), through the shared harness (rtl/tb/cosim_harness.hpp): the Verilated
// stage loaded with each plane lookup's rows (texsim_perspective_setup), every pixel (x, y)
// offered, each output compared with the model's divide (texsim_numerators_at +
// texsim_perspective) and each handshake cycle with the timing model's perspective stage.
// Traces: one stage persp.oOBJECT.BINDING per lookup with the fields of the model's persp
// stage. Waveforms: texsim.perspective (the stage's input) and texsim.lod (its output FIFO's
// consumer).
//
//   perspective_cosim [--config FILE] [--seed N] [--max-report N] [--trace PREFIX]
//                     [--vcd PREFIX] SCENE...
#include <memory>
#include <stdexcept>

#include <verilated.h>

#include "Vtexsim_perspective.h"
#include "cosim_harness.hpp"

namespace {

using texsim::rtl::bits;
using texsim::rtl::sign_extend;

class PerspectiveRtl final : public texsim::rtl::StageRtl {
public:
    PerspectiveRtl(const texsim_perspective_plane& plane, int width)
        : top_(std::make_unique<Vtexsim_perspective>(context_.get())), width_(width) {
        const int cb = RTL_COEF_BITS;
        top_->plane_a_u = bits(plane.a[0], cb);
        top_->plane_b_u = bits(plane.b[0], cb);
        top_->plane_c_u = bits(plane.c[0], cb);
        top_->plane_a_v = bits(plane.a[1], cb);
        top_->plane_b_v = bits(plane.b[1], cb);
        top_->plane_c_v = bits(plane.c[1], cb);
        top_->plane_a_w = bits(plane.a[2], cb);
        top_->plane_b_w = bits(plane.b[2], cb);
        top_->plane_c_w = bits(plane.c[2], cb);
        top_->plane_exp_u = std::uint16_t(plane.exp[0]);
        top_->plane_exp_v = std::uint16_t(plane.exp[1]);
        top_->plane_exp_w = std::uint16_t(plane.exp[2]);
        top_->plane_scale_exp = std::uint16_t(plane.scale_exp);
        top_->in_valid = 0;
        top_->out_ready = 0;
        top_->rst_n = 0;
        top_->clk = 0;
        top_->eval();
        top_->clk = 1;
        top_->eval();
        top_->rst_n = 1;
    }
    ~PerspectiveRtl() override { top_->final(); }
    void drive(bool in_valid, std::uint64_t seq, bool out_ready) override {
        top_->clk = 0;
        top_->in_valid = in_valid;
        top_->in_x = std::uint32_t(seq % std::uint64_t(width_));
        top_->in_y = std::uint32_t(seq / std::uint64_t(width_));
        top_->out_ready = out_ready;
        top_->eval();
    }
    bool in_ready() const override { return top_->in_ready; }
    bool out_valid() const override { return top_->out_valid; }
    void outputs(std::int64_t* f) const override {
        f[0] = sign_extend(top_->out_u, 24);
        f[1] = sign_extend(top_->out_v, 24);
        f[2] = std::int64_t(top_->out_w_mant);
        f[3] = sign_extend(top_->out_w_exp, 32);
        f[4] = std::int64_t(top_->out_recip);
        f[5] = std::int64_t(top_->out_flags);
    }
    void rise() override {
        top_->clk = 1;
        top_->eval();
    }

private:
    std::unique_ptr<VerilatedContext> context_ = std::make_unique<VerilatedContext>();
    std::unique_ptr<Vtexsim_perspective> top_;
    int width_;
};

class PerspectiveCosim final : public texsim::rtl::StageCosim {
public:
    const char* tool() const override { return "perspective_cosim"; }
    const char* stage() const override { return "perspective"; }
    const char* next_stage() const override { return "lod"; }
    const char* trace_stage() const override { return "persp"; }
    texsim::timing::StageKind kind() const override {
        return texsim::timing::StageKind::Perspective;
    }
    std::vector<texsim::rtl::Parameter> parameters() const override {
        return {{"persp.coef_bits", RTL_COEF_BITS},
                {"persp.seed_index_bits", RTL_SEED_INDEX_BITS},
                {"persp.seed_bits", RTL_SEED_BITS},
                {"persp.newton_steps", RTL_NEWTON_STEPS},
                {"persp.recip_frac_bits", RTL_RECIP_FRAC_BITS},
                {"persp.uv_frac_bits", RTL_UV_FRAC_BITS},
                {"timing.mul_latency", RTL_MUL_LATENCY}};
    }
    std::vector<texsim::trace::FieldSpec> fields() const override {
        using texsim::trace::FieldSpec;
        return {FieldSpec{"u", 16, 8, true},       FieldSpec{"v", 16, 8, true},
                FieldSpec{"w_mant", 0, 40, false}, FieldSpec{"w_exp", 16, 0, true},
                FieldSpec{"recip", 2, 40, false},  FieldSpec{"flags", 3, 0, false}};
    }
    std::vector<std::string> tallies() const override { return {"behind the eye", "saturated"}; }
    std::unique_ptr<texsim::rtl::StageRtl> open(texsim_model* model, int object,
                                                texsim_binding binding, int width, int) override {
        texsim_perspective_plane plane{};
        if (texsim_perspective_setup(model, object, binding, &plane) != TEXSIM_OK) return nullptr;
        return std::make_unique<PerspectiveRtl>(plane, width);
    }
    unsigned expected(texsim_model* model, int object, texsim_binding binding, int x, int y,
                      std::int64_t* f) override {
        texsim_numerators num{};
        texsim_perspective_out want{};
        if (texsim_numerators_at(model, object, binding, x, y, &num) != TEXSIM_OK ||
            texsim_perspective(model, object, binding, &num, &want) != TEXSIM_OK)
            throw std::runtime_error(texsim_last_error());
        f[0] = want.u_raw;
        f[1] = want.v_raw;
        f[2] = want.w_mant_raw;
        f[3] = want.w_exp;
        f[4] = want.recip_raw;
        f[5] = want.flags;
        return ((want.flags & 1) != 0 ? 1u : 0u) | ((want.flags & 6) != 0 ? 2u : 0u);
    }
};

} // namespace

int main(int argc, char** argv) {
    PerspectiveCosim stage;
    return texsim::rtl::cosim_main(stage, argc, argv);
}
