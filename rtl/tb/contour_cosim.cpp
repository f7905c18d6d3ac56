// Co-simulation of the RTL contour stage (rtl/contour/texsim_contour.sv) with the model
// (docs/rtl.md), through the shared harness (rtl/tb/cosim_harness.hpp): for each contour plane
// whose stage is on, its shape lookup's every pixel (x, y) offered with the inputs the model's
// stages give it — t, the shape's blended T with guard bits (texsim_numerators_at,
// texsim_perspective, texsim_lod, texsim_address, texsim_filter: unrounded_raw[3]), the stage's
// λ (texsim_contour_lambda of the shape's LOD λ), and the layers' colours (texsim_filter's rgba
// of the inside / outside lookup where textured, else texsim_contour_setup's constants) — each
// output compared with texsim_contour (ContourUnit::compute) and each handshake cycle with the
// timing model's contour stage. Traces: one stage contour.oOBJECT.shape per plane with the
// fields of the model's contour trace stage. Waveforms: texsim.contour (the stage's input) and
// texsim.retire (its output FIFO's consumer: the timing model has no stage after it).
//
//   contour_cosim [--config FILE] [--seed N] [--max-report N] [--trace PREFIX] [--vcd PREFIX]
//                 SCENE...
#include <memory>
#include <stdexcept>
#include <vector>

#include <verilated.h>

#include "Vtexsim_contour.h"
#include "cosim_harness.hpp"
#include "stage_ports.hpp"

namespace {

using texsim::rtl::model_front;
using texsim::rtl::ModelFront;
using texsim::rtl::throw_on_error;

// A pixel's input to the stage, as the model's stages give it.
struct ContourPixel {
    std::uint16_t t_raw;     // Blend raw u8.8
    std::int32_t lambda_raw; // the stage's λ, s5.8
    std::uint8_t inside[4], outside[4];
};

std::uint32_t packed(const std::uint8_t (&c)[4]) {
    return std::uint32_t(c[0]) | std::uint32_t(c[1]) << 8 | std::uint32_t(c[2]) << 16 |
           std::uint32_t(c[3]) << 24;
}

// The filtered lookup of `binding` at (x, y) through the model's stages, and its LOD output.
texsim_filter_out lookup(texsim_model* model, int object, texsim_binding binding, int x, int y,
                         texsim_lod_out& l) {
    const ModelFront front = model_front(model, object, binding, x, y);
    texsim_address_out a{};
    texsim_filter_out f{};
    l = front.lod;
    throw_on_error(
        texsim_address(model, object, binding, front.persp.u_raw, front.persp.v_raw, &l, &a));
    throw_on_error(texsim_filter(model, object, binding, &a, l.gamma_raw, &f));
    return f;
}

class ContourRtl final : public texsim::rtl::StageRtl {
public:
    explicit ContourRtl(std::shared_ptr<const std::vector<ContourPixel>> pixels)
        : top_(std::make_unique<Vtexsim_contour>(context_.get(), "texsim")),
          pixels_(std::move(pixels)) {
        texsim::rtl::reset(*top_);
    }
    ~ContourRtl() override { top_->final(); }
    void drive(bool in_valid, std::uint64_t seq, bool out_ready) override {
        const ContourPixel& p = (*pixels_)[in_valid ? seq : 0];
        top_->clk = 0;
        top_->in_valid = in_valid;
        top_->in_t = p.t_raw;
        top_->in_lambda = std::uint16_t(texsim::rtl::bits(p.lambda_raw, 13));
        top_->in_inside = packed(p.inside);
        top_->in_outside = packed(p.outside);
        top_->out_ready = out_ready;
        top_->eval();
    }
    bool in_ready() const override { return top_->in_ready; }
    bool out_valid() const override { return top_->out_valid; }
    // In the order of ContourCosim::fields().
    void outputs(std::int64_t* f) const override {
        using texsim::rtl::sign_extend;
        f[0] = top_->out_t;
        f[1] = top_->out_t8;
        for (int c = 0; c < 4; ++c) f[2 + c] = std::int64_t(top_->out_rgba >> (8 * c) & 0xff);
        f[6] = sign_extend(top_->out_lambda, 13);
        f[7] = top_->out_magnified;
        f[8] = top_->out_shift;
        f[9] = top_->out_gamma;
        f[10] = sign_extend(top_->out_delta, 18);
    }
    void rise() override {
        top_->clk = 1;
        top_->eval();
    }

private:
    std::unique_ptr<VerilatedContext> context_ = std::make_unique<VerilatedContext>();
    std::unique_ptr<Vtexsim_contour> top_;
    std::shared_ptr<const std::vector<ContourPixel>> pixels_; // per pixel, scanline order
};

class ContourCosim final : public texsim::rtl::StageCosim {
public:
    const char* tool() const override { return "contour_cosim"; }
    const char* stage() const override { return "contour"; }
    const char* next_stage() const override { return "retire"; }
    const char* trace_stage() const override { return "contour"; }
    std::vector<texsim::timing::StageKind> kinds() const override {
        return {texsim::timing::StageKind::Contour};
    }
    const char* output_stage() const override { return "contour"; }
    const char* parameters() const override { return RTL_PARAMETERS; }
    // The model's contour trace stage's fields (sim/testbench/trace_sink.cpp), in its order.
    std::vector<texsim::trace::FieldSpec> fields() const override {
        using texsim::trace::FieldSpec;
        return {FieldSpec{"T", 1, 16, false},    FieldSpec{"t8", 8, 0, false},
                FieldSpec{"r", 8, 0, false},     FieldSpec{"g", 8, 0, false},
                FieldSpec{"b", 8, 0, false},     FieldSpec{"a", 8, 0, false},
                FieldSpec{"lambda", 5, 8, true}, FieldSpec{"magnified", 1, 0, false},
                FieldSpec{"shift", 8, 0, false}, FieldSpec{"gamma", 0, 16, false},
                FieldSpec{"delta", 2, 16, true}};
    }
    std::vector<std::string> tallies() const override {
        return {"magnified", "T saturated", "D saturated", "between the layers"};
    }
    // Only a contour plane's shape lookup: the stage's pixels are the shape's.
    std::unique_ptr<texsim::rtl::StageRtl>
    open(texsim_model* model, int object, texsim_binding binding, int width, int height) override {
        texsim_object_info oi{};
        if (binding != TEXSIM_SHAPE || texsim_object(model, object, &oi) != TEXSIM_OK ||
            !oi.contour)
            return nullptr;
        texsim_contour_constants c{};
        throw_on_error(texsim_contour_setup(model, object, &c));
        auto pixels = std::make_shared<std::vector<ContourPixel>>();
        pixels->reserve(std::size_t(width) * std::size_t(height));
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                ContourPixel px{};
                texsim_lod_out l{};
                const texsim_filter_out shape = lookup(model, object, TEXSIM_SHAPE, x, y, l);
                px.t_raw = shape.unrounded_raw[3];
                throw_on_error(texsim_contour_lambda(model, l.lambda_raw, &px.lambda_raw));
                for (int k = 0; k < 4; ++k) {
                    px.inside[k] = c.inside[k];
                    px.outside[k] = c.outside[k];
                }
                if (c.inside_textured) {
                    const texsim_filter_out in = lookup(model, object, TEXSIM_INSIDE, x, y, l);
                    for (int k = 0; k < 4; ++k) px.inside[k] = in.rgba[k];
                }
                if (c.outside_textured) {
                    const texsim_filter_out out = lookup(model, object, TEXSIM_OUTSIDE, x, y, l);
                    for (int k = 0; k < 4; ++k) px.outside[k] = out.rgba[k];
                }
                pixels->push_back(px);
            }
        pixels_ = pixels;
        width_ = width;
        return std::make_unique<ContourRtl>(std::move(pixels));
    }
    unsigned expected(texsim_model* model, int object, texsim_binding binding, int x, int y,
                      std::int64_t* f) override {
        (void)object;
        (void)binding;
        const ContourPixel& px = (*pixels_)[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
        texsim_contour_out o{};
        throw_on_error(texsim_contour(model, px.t_raw, px.lambda_raw, px.inside, px.outside, &o));
        f[0] = o.t_raw;
        f[1] = o.t8;
        for (int c = 0; c < 4; ++c) f[2 + c] = o.rgba[c];
        f[6] = o.lambda_raw;
        f[7] = o.magnified;
        f[8] = o.shift;
        f[9] = o.gamma_raw;
        f[10] = o.delta_raw;
        constexpr std::int32_t kDeltaMax = (1 << 17) - 1, kOne = 1 << 16;
        const bool t_saturated = o.magnified && (o.t_raw == 0 || o.t_raw == kOne);
        const bool d_saturated = o.delta_raw == kDeltaMax || o.delta_raw == -kDeltaMax - 1;
        const bool between = o.t8 != 0 && o.t_raw != kOne;
        return (o.magnified ? 1u : 0u) | (t_saturated ? 2u : 0u) | (d_saturated ? 4u : 0u) |
               (between ? 8u : 0u);
    }

private:
    // The lookup last opened, the one the harness runs: each pixel's input, the frame's width.
    std::shared_ptr<const std::vector<ContourPixel>> pixels_;
    int width_ = 1;
};

} // namespace

int main(int argc, char** argv) {
    ContourCosim stage;
    return texsim::rtl::cosim_main(stage, argc, argv);
}
