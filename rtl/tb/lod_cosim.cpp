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
#include "stage_ports.hpp"

namespace {

// A pixel's input from the perspective stage.
struct WIn {
    std::int64_t w_mant;
    std::int32_t w_exp;
};

class LodRtl final : public texsim::rtl::StageRtl {
public:
    LodRtl(const texsim_lod_constants& c, std::vector<WIn> w, int width)
        : top_(std::make_unique<Vtexsim_lod>(context_.get())), w_(std::move(w)), width_(width) {
        texsim::rtl::load_lod_constants(*top_, c);
        texsim::rtl::reset(*top_);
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
    void outputs(std::int64_t* f) const override { texsim::rtl::read_lod_outputs(*top_, f); }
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
    std::vector<texsim::timing::StageKind> kinds() const override {
        return {texsim::timing::StageKind::Lod};
    }
    const char* output_stage() const override { return "lod"; }
    const char* parameters() const override { return RTL_PARAMETERS; }
    std::vector<texsim::trace::FieldSpec> fields() const override {
        return texsim::rtl::lod_fields();
    }
    std::vector<std::string> tallies() const override { return texsim::rtl::lod_tallies(); }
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
        return texsim::rtl::lod_expected(model, object, binding, in.w_mant, in.w_exp, x, y, f);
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
