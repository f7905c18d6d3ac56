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
#include "stage_ports.hpp"

namespace {

using texsim::rtl::sign_extend;

class PerspectiveRtl final : public texsim::rtl::StageRtl {
public:
    PerspectiveRtl(const texsim_perspective_plane& plane, int width)
        : top_(std::make_unique<Vtexsim_perspective>(context_.get())), width_(width) {
        texsim::rtl::load_plane(*top_, plane, RTL_COEF_BITS);
        texsim::rtl::reset(*top_);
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
    std::vector<texsim::timing::StageKind> kinds() const override {
        return {texsim::timing::StageKind::Perspective};
    }
    const char* output_stage() const override { return "perspective"; }
    const char* parameters() const override { return RTL_PARAMETERS; }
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
