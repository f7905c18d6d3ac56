// Co-simulation of the perspective and LOD stages chained through a FIFO
// (rtl/chain/texsim_persp_lod.sv) with the model (docs/rtl.md), through the shared harness
// (rtl/tb/cosim_harness.hpp): the Verilated pair loaded with each plane lookup's rows and LOD
// constants, every pixel (x, y) offered to the perspective stage, each LOD output compared with
// the model's perspective divide and LOD (texsim_numerators_at, texsim_perspective,
// texsim_lod), and the cycle each pixel enters the perspective stage and leaves the LOD with
// the timing model's two stages and the FIFO between them. Traces: one stage
// lod.oOBJECT.BINDING per lookup, as lod_cosim's. Waveforms: texsim.perspective (the pair's
// input) and texsim.address (its output FIFO's consumer).
//
//   persp_lod_cosim [--config FILE] [--seed N] [--max-report N] [--trace PREFIX]
//                   [--vcd PREFIX] SCENE...
#include <memory>
#include <stdexcept>

#include <verilated.h>

#include "Vtexsim_persp_lod.h"
#include "cosim_harness.hpp"
#include "stage_ports.hpp"

namespace {

class PairRtl final : public texsim::rtl::StageRtl {
public:
    PairRtl(const texsim_perspective_plane& plane, const texsim_lod_constants& c, int width)
        : top_(std::make_unique<Vtexsim_persp_lod>(context_.get())), width_(width) {
        texsim::rtl::load_plane(*top_, plane, RTL_COEF_BITS);
        texsim::rtl::load_lod_constants(*top_, c);
        texsim::rtl::reset(*top_);
    }
    ~PairRtl() override { top_->final(); }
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
    void outputs(std::int64_t* f) const override { texsim::rtl::read_lod_outputs(*top_, f); }
    void rise() override {
        top_->clk = 1;
        top_->eval();
    }

private:
    std::unique_ptr<VerilatedContext> context_ = std::make_unique<VerilatedContext>();
    std::unique_ptr<Vtexsim_persp_lod> top_;
    int width_;
};

class PairCosim final : public texsim::rtl::StageCosim {
public:
    const char* tool() const override { return "persp_lod_cosim"; }
    std::vector<texsim::timing::StageKind> kinds() const override {
        return {texsim::timing::StageKind::Perspective, texsim::timing::StageKind::Lod};
    }
    const char* stage() const override { return "perspective"; }
    const char* next_stage() const override { return "address"; }
    const char* output_stage() const override { return "lod"; }
    const char* trace_stage() const override { return "lod"; }
    const char* parameters() const override { return RTL_PARAMETERS; }
    std::vector<texsim::trace::FieldSpec> fields() const override {
        return texsim::rtl::lod_fields();
    }
    std::vector<std::string> tallies() const override { return texsim::rtl::lod_tallies(); }
    std::unique_ptr<texsim::rtl::StageRtl> open(texsim_model* model, int object,
                                                texsim_binding binding, int width, int) override {
        texsim_perspective_plane plane{};
        texsim_lod_constants c{};
        if (texsim_perspective_setup(model, object, binding, &plane) != TEXSIM_OK ||
            texsim_lod_setup(model, object, binding, &c) != TEXSIM_OK)
            return nullptr;
        return std::make_unique<PairRtl>(plane, c, width);
    }
    unsigned expected(texsim_model* model, int object, texsim_binding binding, int x, int y,
                      std::int64_t* f) override {
        texsim_numerators num{};
        texsim_perspective_out p{};
        if (texsim_numerators_at(model, object, binding, x, y, &num) != TEXSIM_OK ||
            texsim_perspective(model, object, binding, &num, &p) != TEXSIM_OK)
            throw std::runtime_error(texsim_last_error());
        return texsim::rtl::lod_expected(model, object, binding, p.w_mant_raw, p.w_exp, x, y, f);
    }
};

} // namespace

int main(int argc, char** argv) {
    PairCosim stage;
    return texsim::rtl::cosim_main(stage, argc, argv);
}
