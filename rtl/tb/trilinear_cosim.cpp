// Co-simulation of the RTL trilinear filter stage (rtl/trilinear/texsim_trilinear.sv) with the
// model (docs/rtl.md), through the shared harness (rtl/tb/cosim_harness.hpp): the Verilated
// stage loaded with each plane lookup's filter (texsim_filter_setup), every pixel (x, y) offered
// with the texels and weights the model's stages give it (texsim_numerators_at, texsim_perspective,
// texsim_lod, texsim_address, then texsim_fetch of the fine level and, where the address says
// two_levels, the coarse one), each output compared with the model's fetch and filter on the same
// address (texsim_filter: the binding's nearest, bilinear or trilinear blend) and each handshake
// cycle with the timing model's filter stage, whose II and latency follow the pixel's passes (one
// per level). Traces: one stage tri.oOBJECT.BINDING per lookup with the rounded channels and all
// four unrounded ones. Waveforms: texsim.filter (the stage's input) and texsim.contour (its
// output FIFO's consumer).
//
//   trilinear_cosim [--config FILE] [--seed N] [--max-report N] [--trace PREFIX] [--vcd PREFIX]
//                   SCENE...
#include <memory>
#include <stdexcept>
#include <vector>

#include <verilated.h>
#if VM_TRACE
#include <verilated_vcd_c.h>
#endif

#include "Vtexsim_trilinear.h"
#include "cosim_harness.hpp"
#include "stage_ports.hpp"

namespace {

using texsim::rtl::model_front;
using texsim::rtl::ModelFront;
using texsim::rtl::throw_on_error;

// A pixel's input: the address stage's output and γ (for the model's filter) and the texels the
// fetch gives (the RTL's input).
struct TriPixel {
    texsim_address_out address;
    std::uint16_t gamma_raw;
    std::uint8_t fine[4][4], coarse[4][4];
};

// Texel k of a quad, R in the low byte (the port's 32 bits of texel k).
std::uint32_t texel_bits(const std::uint8_t (&q)[4][4], int k) {
    return std::uint32_t(q[k][0]) | std::uint32_t(q[k][1]) << 8 | std::uint32_t(q[k][2]) << 16 |
           std::uint32_t(q[k][3]) << 24;
}

class TrilinearRtl final : public texsim::rtl::StageRtl {
public:
    TrilinearRtl(const texsim_filter_constants& c,
                 std::shared_ptr<const std::vector<TriPixel>> pixels)
        : top_(std::make_unique<Vtexsim_trilinear>(context_.get(), "texsim")),
          pixels_(std::move(pixels)) {
        top_->setup_filter = c.filter;
        texsim::rtl::reset(*top_);
    }
    ~TrilinearRtl() override {
        trace_close();
        top_->final();
    }
    void drive(bool in_valid, std::uint64_t seq, bool out_ready) override {
        const TriPixel& p = (*pixels_)[in_valid ? seq : 0];
        top_->clk = 0;
        top_->in_valid = in_valid;
        top_->in_two_levels = p.address.two_levels;
        for (int k = 0; k < 4; ++k) {
            top_->in_fine[k] = texel_bits(p.fine, k);
            top_->in_coarse[k] = texel_bits(p.coarse, k);
        }
        top_->in_f_alpha = std::uint8_t(p.address.fine.alpha_raw);
        top_->in_f_beta = std::uint8_t(p.address.fine.beta_raw);
        top_->in_c_alpha = std::uint8_t(p.address.coarse.alpha_raw);
        top_->in_c_beta = std::uint8_t(p.address.coarse.beta_raw);
        top_->in_gamma = std::uint8_t(p.gamma_raw);
        top_->out_ready = out_ready;
        top_->eval();
    }
    bool in_ready() const override { return top_->in_ready; }
    bool out_valid() const override { return top_->out_valid; }
    void outputs(std::int64_t* f) const override {
        for (int c = 0; c < 4; ++c) {
            f[c] = std::int64_t(top_->out_rgba >> (8 * c) & 0xff);
            f[4 + c] = std::int64_t(top_->out_unrounded >> (16 * c) & 0xffff);
        }
    }
    void rise() override {
        top_->clk = 1;
        top_->eval();
    }
#if VM_TRACE
    // Every signal of the design, under scope texsim (its ports) and texsim.texsim_trilinear.
    bool traces() const override {
        return true;
    }
    void trace_open(const std::string& path) override {
        context_->traceEverOn(true);
        vcd_ = std::make_unique<VerilatedVcdC>();
        top_->trace(vcd_.get(), 99);
        // The handshake waveforms' time unit (vcd_writer.cpp: 1 ns, two a cycle).
        vcd_->set_time_unit("1ns");
        vcd_->set_time_resolution("1ns");
        vcd_->open(path.c_str());
    }
    void trace_dump(std::uint64_t time) override {
        if (vcd_) vcd_->dump(time);
    }
    void trace_close() override {
        if (vcd_) vcd_->close();
        vcd_.reset();
    }
#else
    void trace_close() override {}
#endif

private:
#if VM_TRACE
    std::unique_ptr<VerilatedVcdC> vcd_;
#endif
    std::unique_ptr<VerilatedContext> context_ = std::make_unique<VerilatedContext>();
    std::unique_ptr<Vtexsim_trilinear> top_;
    std::shared_ptr<const std::vector<TriPixel>> pixels_; // per pixel, scanline order
};

class TrilinearCosim final : public texsim::rtl::StageCosim {
public:
    const char* tool() const override { return "trilinear_cosim"; }
    const char* stage() const override { return "filter"; }
    const char* next_stage() const override { return "contour"; }
    const char* trace_stage() const override { return "tri"; }
    std::vector<texsim::timing::StageKind> kinds() const override {
        return {texsim::timing::StageKind::Filter};
    }
    const char* output_stage() const override { return "tri"; }
    const char* parameters() const override { return RTL_PARAMETERS; }
    std::vector<texsim::trace::FieldSpec> fields() const override {
        using texsim::trace::FieldSpec;
        std::vector<FieldSpec> f;
        for (const char* c : {"r", "g", "b", "t"}) f.push_back(FieldSpec{c, 8, 0, false});
        for (const char* c : {"r", "g", "b", "t"})
            f.push_back(FieldSpec{std::string(c) + "_unrounded", 8, 8, false});
        return f;
    }
    std::vector<std::string> tallies() const override {
        return {"nearest", "one level", "two levels"};
    }
    std::unique_ptr<texsim::rtl::StageRtl>
    open(texsim_model* model, int object, texsim_binding binding, int width, int height) override {
        texsim_filter_constants c{};
        if (texsim_filter_setup(model, object, binding, &c) != TEXSIM_OK) return nullptr;
        filter_ = c.filter;
        // Each pixel's address and texels, from the model's stages.
        auto pixels = std::make_shared<std::vector<TriPixel>>();
        pixels->reserve(std::size_t(width) * std::size_t(height));
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const ModelFront front = model_front(model, object, binding, x, y);
                const texsim_lod_out& l = front.lod;
                TriPixel px{};
                throw_on_error(texsim_address(model, object, binding, front.persp.u_raw,
                                              front.persp.v_raw, &l, &px.address));
                px.gamma_raw = l.gamma_raw;
                throw_on_error(texsim_fetch(model, object, binding, &px.address.fine, px.fine));
                if (px.address.two_levels)
                    throw_on_error(
                        texsim_fetch(model, object, binding, &px.address.coarse, px.coarse));
                pixels->push_back(px);
            }
        pixels_ = pixels;
        width_ = width;
        return std::make_unique<TrilinearRtl>(c, std::move(pixels));
    }
    unsigned expected(texsim_model* model, int object, texsim_binding binding, int x, int y,
                      std::int64_t* f) override {
        const TriPixel& px = (*pixels_)[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
        texsim_filter_out want{};
        throw_on_error(texsim_filter(model, object, binding, &px.address, px.gamma_raw, &want));
        for (int k = 0; k < 4; ++k) {
            f[k] = want.rgba[k];
            f[4 + k] = want.unrounded_raw[k];
        }
        if (filter_ == TEXSIM_NEAREST) return 1;
        return px.address.two_levels ? 4 : 2;
    }
    // The filter's passes (sim/timing/texture_memory.cpp): the fine level, and the coarse one
    // where the address blends two.
    void work(std::uint64_t seq, texsim::timing::PixelWork& w) const override {
        const TriPixel& px = (*pixels_)[std::size_t(seq)];
        w.filter_passes = px.address.two_levels ? 2 : 1;
        w.level = px.address.fine.level;
    }

private:
    // The lookup last opened, the one the harness runs: its filter, each pixel's input, the
    // frame's width.
    std::uint8_t filter_ = TEXSIM_TRILINEAR;
    std::shared_ptr<const std::vector<TriPixel>> pixels_;
    int width_ = 1;
};

} // namespace

int main(int argc, char** argv) {
    TrilinearCosim stage;
    return texsim::rtl::cosim_main(stage, argc, argv);
}
