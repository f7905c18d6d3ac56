// Co-simulation of the RTL perspective stage (rtl/perspective/texsim_perspective.sv) with the
// model (docs/rtl.md). For every plane lookup of each scene, every pixel of the frame goes
// through the Verilated RTL; each output the RTL hands on is compared bit for bit with the
// model's divide through the C API (texsim_numerators_at, texsim_perspective), and the cycle
// in which the RTL accepts and hands on each pixel with the timing model's PipeStage
// (sim/timing) run on the same input and output FIFOs:
//   - free-running (a pixel offered every cycle, the output always taken): also latency
//     = stage_timing().perspective and initiation interval 1 on every pixel;
//   - seeded random backpressure: the producer offers and the consumer takes with
//     probability 1/2 each cycle, the same draws for both;
//   - heavy backpressure: a pixel offered every cycle, taken with probability 1/4 (the stage
//     and its FIFOs fill up).
// A mismatch is named: scene, object, binding, pixel, field, the RTL's and the model's value.
// With --trace PREFIX (one scene), the free-running pass's outputs are also written as two
// traces (docs/trace_format.md), PREFIX.rtl.trace and PREFIX.model.trace, one stage
// persp.oOBJECT.BINDING per lookup, so that `texsim diff` names a difference too.
//
// With --vcd PREFIX (one scene), the first lookup's backpressure pass writes the handshakes of
// its first kVcdCycles cycles as two waveforms, PREFIX.rtl.vcd and PREFIX.model.vcd (the
// timing model's PipeStage), with the signal names of the timing model's VCD (docs/timing.md):
// texsim.clk, texsim.perspective.{valid,ready,x,y} and texsim.lod.{valid,ready,x,y}.
//
//   perspective_cosim [--config FILE] [--seed N] [--max-report N] [--trace PREFIX]
//                     [--vcd PREFIX] SCENE...
// Exit 0 when every field and cycle agrees, 1 on any difference, 2 on bad input.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <verilated.h>

#include "Vtexsim_perspective.h"
#include "texsim/config.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"
#include "texsim/texsim.h"
#include "texsim/trace.hpp"
#include "timing/pipe_stage.hpp"
#include "timing/stage_timing.hpp"
#include "timing/timed_fifo.hpp"
#include "timing/transaction_pool.hpp"
#include "timing/vcd_writer.hpp"

namespace {

// The RTL's parameters, as rtl/CMakeLists.txt verilated it: the knobs they stand for.
struct Parameter {
    const char* knob;
    std::int64_t value;
};
const Parameter kParameters[] = {
    {"persp.coef_bits", RTL_COEF_BITS},
    {"persp.seed_index_bits", RTL_SEED_INDEX_BITS},
    {"persp.seed_bits", RTL_SEED_BITS},
    {"persp.newton_steps", RTL_NEWTON_STEPS},
    {"persp.recip_frac_bits", RTL_RECIP_FRAC_BITS},
    {"persp.uv_frac_bits", RTL_UV_FRAC_BITS},
    {"timing.mul_latency", RTL_MUL_LATENCY},
};

std::uint64_t bits(std::int64_t v, int n) {
    return std::uint64_t(v) & (n >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << n) - 1);
}
std::int64_t sign_extend(std::uint64_t v, int n) {
    const std::uint64_t m = std::uint64_t(1) << (n - 1);
    return std::int64_t((bits(std::int64_t(v), n) ^ m) - m);
}

struct Options {
    std::string config;
    std::uint32_t seed = 1;
    int max_report = 10;
    std::string trace; // PREFIX of the two traces, or empty
    std::string vcd;   // PREFIX of the two waveforms, or empty
    std::vector<std::string> scenes;
};

// One lookup's pixels through the RTL and the timing model under one regime.
struct Run {
    const char* regime;
    double offer, take; // per-cycle probability that the producer offers / the consumer takes
};

// A stage record of either side, for the traces.
struct TraceRecord {
    int y, x;
    std::size_t stage;
    std::vector<std::uint64_t> bits;
    bool operator<(const TraceRecord& o) const {
        return y != o.y ? y < o.y : x != o.x ? x < o.x : stage < o.stage;
    }
};

const char* const kBindingNames[] = {"texture", "shape", "inside", "outside"};

constexpr std::uint64_t kVcdCycles = 1024;

// One side's handshakes under the timing model's VCD names (sim/timing/vcd_writer.cpp): the
// stage's input (scope perspective) and its output FIFO's consumer, the next stage's input
// (scope lod); x, y of the pixel at each FIFO's head (0xffff: none). Two VCD times a cycle.
class HandshakeVcd {
public:
    explicit HandshakeVcd(const std::string& path) : vcd_(path) {
        clk_ = texsim::timing::begin_texsim_scope(vcd_);
        for (const char* name : {"perspective", "lod"})
            wires_.push_back(texsim::timing::add_handshake_wires(vcd_, name));
        vcd_.end_scope();
        vcd_.end_definitions();
    }
    void rise(std::uint64_t t) { vcd_.set(2 * t, clk_, 1); }
    // Scope k (0 perspective, 1 lod) at cycle t: the handshake and the head of `fifo`.
    void stage(std::uint64_t t, int k, bool valid, bool ready,
               const texsim::timing::TimedFifo& fifo, int width) {
        stage(t, k, valid, ready, fifo.has_entry(), fifo.has_entry() ? fifo.front().seq : 0, width);
    }
    // The same with the head given: pixel `seq`, when `head`.
    void stage(std::uint64_t t, int k, bool valid, bool ready, bool head, std::uint64_t seq,
               int width) {
        const std::int64_t x = head ? std::int64_t(seq % std::uint64_t(width)) : -1;
        const std::int64_t y = head ? std::int64_t(seq / std::uint64_t(width)) : -1;
        texsim::timing::set_handshake(vcd_, 2 * t, wires_[std::size_t(k)], valid, ready, x, y);
    }
    void fall(std::uint64_t t) { vcd_.set(2 * t + 1, clk_, 0); }
    void seal() { vcd_.seal(); }
    void publish() { vcd_.publish(); }

private:
    texsim::timing::VcdWriter vcd_;
    int clk_ = 0;
    std::vector<texsim::timing::HandshakeWires> wires_;
};

// The two waveforms of --vcd.
struct Waves {
    explicit Waves(const std::string& prefix)
        : rtl(prefix + ".rtl.vcd"), model(prefix + ".model.vcd") {}
    HandshakeVcd rtl, model;
};

struct Counts {
    std::uint64_t pixels = 0, field_mismatches = 0, cycle_differences = 0;
    std::uint64_t behind = 0, saturated = 0; // the model's flags: the hard cases covered
};

class Cosim {
public:
    Cosim(const Options& o) : opt_(o) {}

    int run_scene(const std::string& scene_path) {
        texsim_model* model = nullptr;
        if (texsim_model_create(scene_path.c_str(),
                                opt_.config.empty() ? nullptr : opt_.config.c_str(),
                                &model) != TEXSIM_OK) {
            std::fprintf(stderr, "perspective_cosim: %s\n", texsim_last_error());
            return 2;
        }
        const std::unique_ptr<texsim_model, void (*)(texsim_model*)> owner(model,
                                                                           texsim_model_destroy);
        for (const Parameter& p : kParameters) {
            std::int64_t v = 0;
            if (texsim_knob(model, p.knob, &v) != TEXSIM_OK || v != p.value) {
                std::fprintf(stderr,
                             "perspective_cosim: %s: %s is %lld, the RTL was built with %lld "
                             "(rtl/CMakeLists.txt)\n",
                             scene_path.c_str(), p.knob, (long long)v, (long long)p.value);
                return 2;
            }
        }
        // The timing model's stage at the same knobs.
        texsim::Scene scene = texsim::load_scene(scene_path);
        if (!opt_.config.empty()) scene.hardware = texsim::load_config_file(opt_.config);
        timing_ = texsim::timing::stage_timing(scene.hardware);
        fifo_depth_ = int(scene.hardware.timing_fifo_depth);

        texsim_scene_info info{};
        texsim_scene(model, &info);
        scene_ = scene_path;
        width_ = info.width;
        height_ = info.height;
        Counts before = counts_;
        int lookups = 0;
        header_ = texsim::trace::Header{};
        header_.model_version = TEXSIM_VERSION;
        header_.config_hash = texsim::config_hash(scene.hardware);
        header_.scene = scene_path;
        header_.width = width_;
        header_.height = height_;
        records_[0].clear();
        records_[1].clear();
        for (int object = 0; object < info.objects; ++object) {
            texsim_object_info oi{};
            texsim_object(model, object, &oi);
            if (!oi.plane) continue;
            for (int b = TEXSIM_TEXTURE; b <= TEXSIM_OUTSIDE; ++b) {
                texsim_perspective_plane plane{};
                if (texsim_perspective_setup(model, object, texsim_binding(b), &plane) != TEXSIM_OK)
                    continue; // the plane has no such lookup
                ++lookups;
                namespace tr = texsim::trace;
                stage_ = header_.stages.size();
                header_.stages.push_back(
                    {"persp.o" + std::to_string(object) + "." + kBindingNames[b],
                     {tr::FieldSpec{"u", 16, 8, true}, tr::FieldSpec{"v", 16, 8, true},
                      tr::FieldSpec{"w_mant", 0, 40, false}, tr::FieldSpec{"w_exp", 16, 0, true},
                      tr::FieldSpec{"recip", 2, 40, false}, tr::FieldSpec{"flags", 3, 0, false}}});
                const Run runs[] = {{"free-running", 1.0, 1.0},
                                    {"random backpressure", 0.5, 0.5},
                                    {"heavy backpressure", 1.0, 0.25}};
                for (const Run& r : runs) {
                    tracing_ = !opt_.trace.empty() && &r == &runs[0];
                    const bool waves = !opt_.vcd.empty() && lookups == 1 && &r == &runs[1];
                    if (waves) waves_ = std::make_unique<Waves>(opt_.vcd);
                    run_lookup(model, object, texsim_binding(b), plane, r,
                               waves ? waves_.get() : nullptr);
                    if (waves) {
                        waves_->rtl.seal();
                        waves_->model.seal();
                        waves_->rtl.publish();
                        waves_->model.publish();
                    }
                }
            }
        }
        if (!opt_.trace.empty()) write_traces();
        std::printf("perspective_cosim: %s: %d lookups, %llu pixel passes (%llu behind the eye, "
                    "%llu saturated), %llu mismatching fields, %llu cycle differences\n",
                    scene_path.c_str(), lookups,
                    (unsigned long long)(counts_.pixels - before.pixels),
                    (unsigned long long)(counts_.behind - before.behind),
                    (unsigned long long)(counts_.saturated - before.saturated),
                    (unsigned long long)(counts_.field_mismatches - before.field_mismatches),
                    (unsigned long long)(counts_.cycle_differences - before.cycle_differences));
        return 0;
    }

    const Counts& counts() const { return counts_; }

private:
    // Both sides' records in scanline order, a pixel's lookups in scene order.
    void write_traces() {
        const char* const side[] = {".rtl.trace", ".model.trace"};
        std::vector<texsim::trace::Writer> writers;
        for (int k = 0; k < 2; ++k) {
            std::sort(records_[k].begin(), records_[k].end());
            writers.emplace_back(opt_.trace + side[k], header_);
            for (const TraceRecord& r : records_[k])
                writers.back().write(r.x, r.y, r.stage, r.bits);
            writers.back().seal();
        }
        for (auto& w : writers) w.publish();
    }

    void report(const char* what, const std::string& text) {
        if (reported_[what]++ < opt_.max_report)
            std::printf("perspective_cosim: %s: %s %s\n", scene_.c_str(), what, text.c_str());
    }

    void run_lookup(texsim_model* model, int object, texsim_binding binding,
                    const texsim_perspective_plane& plane, const Run& run, Waves* waves) {
        using namespace texsim::timing;
        const auto top = std::make_unique<Vtexsim_perspective>(context_.get());
        const int cb = RTL_COEF_BITS;
        top->plane_a_u = bits(plane.a[0], cb);
        top->plane_b_u = bits(plane.b[0], cb);
        top->plane_c_u = bits(plane.c[0], cb);
        top->plane_a_v = bits(plane.a[1], cb);
        top->plane_b_v = bits(plane.b[1], cb);
        top->plane_c_v = bits(plane.c[1], cb);
        top->plane_a_w = bits(plane.a[2], cb);
        top->plane_b_w = bits(plane.b[2], cb);
        top->plane_c_w = bits(plane.c[2], cb);
        top->plane_exp_u = std::uint16_t(plane.exp[0]);
        top->plane_exp_v = std::uint16_t(plane.exp[1]);
        top->plane_exp_w = std::uint16_t(plane.exp[2]);
        top->plane_scale_exp = std::uint16_t(plane.scale_exp);
        top->in_valid = 0;
        top->out_ready = 0;
        top->rst_n = 0;
        top->clk = 0;
        top->eval();
        top->clk = 1;
        top->eval();
        top->rst_n = 1;

        const std::uint64_t n = std::uint64_t(width_) * std::uint64_t(height_);
        // The pixels' cycles: accepted by the stage, handed on (RTL and timing model).
        std::vector<std::uint64_t> rtl_in(n), rtl_out(n), model_in(n), model_out(n);
        TimedFifo rtl_src(fifo_depth_), rtl_dst(fifo_depth_), model_src(fifo_depth_),
            model_dst(fifo_depth_);
        PipeStage stage("perspective", StageKind::Perspective, timing_, &model_src, &model_dst);
        TransactionPool pool(1);
        std::mt19937 rng(opt_.seed ^ std::uint32_t(object * 131 + int(binding)));
        std::bernoulli_distribution offer(run.offer), take(run.take);
        std::uint64_t rtl_next = 0, model_next = 0, rtl_done = 0, model_done = 0;
        std::uint64_t model_accepted = 0;
        const auto no_retire = [](std::uint64_t, std::uint64_t) {};
        const std::uint64_t limit = 64 * (n + 64) + 1000;
        for (std::uint64_t t = 0; (rtl_done < n || model_done < n) && t < limit; ++t) {
            // The producer and the consumer: one draw each per cycle, for both.
            const bool o = offer(rng), k = take(rng);
            const bool vcd = waves && t < kVcdCycles;
            if (vcd) {
                waves->rtl.rise(t);
                waves->model.rise(t);
                waves->rtl.stage(t, 1, rtl_dst.can_pop(t), k, rtl_dst, width_);
                waves->model.stage(t, 1, model_dst.can_pop(t), k, model_dst, width_);
            }
            if (o && rtl_next < n && rtl_src.can_push(t)) rtl_src.push({rtl_next++, t + 1}, t);
            if (o && model_next < n && model_src.can_push(t))
                model_src.push({model_next++, t + 1}, t);
            if (k && rtl_dst.can_pop(t)) rtl_dst.pop(t);
            if (k && model_dst.can_pop(t)) model_dst.pop(t);

            // The RTL's cycle t: the handshakes, then the clock edge.
            const bool in_valid = rtl_src.can_pop(t);
            const std::uint64_t seq = in_valid ? rtl_src.front().seq : 0;
            top->clk = 0;
            top->in_valid = in_valid;
            top->in_x = std::uint32_t(seq % std::uint64_t(width_));
            top->in_y = std::uint32_t(seq / std::uint64_t(width_));
            top->out_ready = rtl_dst.can_push(t);
            top->eval();
            if (vcd) waves->rtl.stage(t, 0, in_valid, top->in_ready, rtl_src, width_);
            if (top->out_valid && top->out_ready) {
                check_output(model, object, binding, *top, rtl_done);
                rtl_out[rtl_done] = t;
                rtl_dst.push({rtl_done++, t + 1}, t);
            }
            if (in_valid && top->in_ready) rtl_in[rtl_src.pop(t).seq] = t;
            top->clk = 1;
            top->eval();

            // The timing model's cycle t (the head's x, y taken before the step pops it).
            StageSignals sig;
            CycleSignals cycle;
            const FifoEntry head = model_src.has_entry() ? model_src.front() : FifoEntry{};
            const bool had = model_src.has_entry();
            const int did =
                stage.step<true, PipeStage::Work::Fixed, false>(t, pool, no_retire, &sig, &cycle);
            if (vcd) waves->model.stage(t, 0, sig.valid, sig.ready, had, head.seq, width_);
            if (vcd) {
                waves->rtl.fall(t);
                waves->model.fall(t);
            }
            if (did & PipeStage::kPopped) model_in[model_accepted++] = t;
            if (did & PipeStage::kPushed) model_out[model_done++] = t;
        }
        compare_cycles(object, binding, run, "accepted", rtl_in, model_in, n, model_accepted);
        compare_cycles(object, binding, run, "handed on", rtl_out, model_out, rtl_done, model_done);
        if (run.offer == 1.0 && run.take == 1.0)
            check_free_running(object, binding, rtl_in, rtl_out, n);
        top->final();
    }

    // The cycles in which the RTL and the timing model did `what` with each pixel.
    void compare_cycles(int object, texsim_binding binding, const Run& run, const char* what,
                        const std::vector<std::uint64_t>& rtl_out,
                        const std::vector<std::uint64_t>& model_out, std::uint64_t rtl_done,
                        std::uint64_t model_done) {
        if (rtl_done != model_done) {
            ++counts_.cycle_differences;
            report("CYCLES", "object " + std::to_string(object) + " binding " +
                                 std::to_string(int(binding)) + " (" + run.regime + "): the RTL " +
                                 what + " " + std::to_string(rtl_done) +
                                 " pixels, the timing model " + std::to_string(model_done));
            return;
        }
        for (std::uint64_t i = 0; i < rtl_done; ++i)
            if (rtl_out[i] != model_out[i]) {
                ++counts_.cycle_differences;
                report("CYCLES", "object " + std::to_string(object) + " binding " +
                                     std::to_string(int(binding)) + " (" + run.regime +
                                     ") pixel (" + std::to_string(i % std::uint64_t(width_)) +
                                     ", " + std::to_string(i / std::uint64_t(width_)) + ") " +
                                     what + " in cycle " + std::to_string(rtl_out[i]) +
                                     " by the RTL, " + std::to_string(model_out[i]) +
                                     " by the timing model");
            }
    }

    // Without backpressure every pixel takes exactly the stage's latency, one per cycle.
    void check_free_running(int object, texsim_binding binding,
                            const std::vector<std::uint64_t>& in,
                            const std::vector<std::uint64_t>& out, std::uint64_t n) {
        const std::uint64_t latency = std::uint64_t(timing_.perspective);
        for (std::uint64_t i = 0; i < n; ++i) {
            const bool late = out[i] + 1 - in[i] != latency;
            const bool gap = i > 0 && in[i] != in[i - 1] + 1;
            if (late || gap) {
                ++counts_.cycle_differences;
                report("CYCLES", "object " + std::to_string(object) + " binding " +
                                     std::to_string(int(binding)) + " pixel " + std::to_string(i) +
                                     ": latency " + std::to_string(out[i] + 1 - in[i]) +
                                     " (timing model " + std::to_string(latency) + "), accepted " +
                                     std::to_string(i > 0 ? in[i] - in[i - 1] : 1) +
                                     " cycles after the previous (II 1)");
            }
        }
    }

    void check_output(texsim_model* model, int object, texsim_binding binding,
                      const Vtexsim_perspective& top, std::uint64_t seq) {
        const int x = int(seq % std::uint64_t(width_)), y = int(seq / std::uint64_t(width_));
        texsim_numerators num{};
        texsim_perspective_out want{};
        if (texsim_numerators_at(model, object, binding, x, y, &num) != TEXSIM_OK ||
            texsim_perspective(model, object, binding, &num, &want) != TEXSIM_OK)
            throw std::runtime_error(texsim_last_error());
        ++counts_.pixels;
        counts_.behind += (want.flags & 1) != 0;
        counts_.saturated += (want.flags & 6) != 0;
        const struct {
            const char* field;
            std::int64_t rtl, model;
        } fields[] = {
            {"u", sign_extend(top.out_u, 24), want.u_raw},
            {"v", sign_extend(top.out_v, 24), want.v_raw},
            {"w_mant", std::int64_t(top.out_w_mant), want.w_mant_raw},
            {"w_exp", sign_extend(top.out_w_exp, 32), want.w_exp},
            {"recip", std::int64_t(top.out_recip), want.recip_raw},
            {"flags", std::int64_t(top.out_flags), want.flags},
        };
        if (tracing_) {
            const texsim::trace::StageSpec& st = header_.stages[stage_];
            std::vector<std::uint64_t> rtl, mod;
            for (std::size_t i = 0; i < st.fields.size(); ++i) {
                rtl.push_back(std::uint64_t(fields[i].rtl) & st.fields[i].mask());
                mod.push_back(std::uint64_t(fields[i].model) & st.fields[i].mask());
            }
            records_[0].push_back({y, x, stage_, rtl});
            records_[1].push_back({y, x, stage_, mod});
        }
        for (const auto& f : fields)
            if (f.rtl != f.model) {
                ++counts_.field_mismatches;
                char text[256];
                std::snprintf(text, sizeof text,
                              "object %d binding %d pixel (%d, %d) field perspective.%s: rtl "
                              "%lld (0x%llx), model %lld (0x%llx)",
                              object, int(binding), x, y, f.field, (long long)f.rtl,
                              (unsigned long long)f.rtl, (long long)f.model,
                              (unsigned long long)f.model);
                report("MISMATCH", text);
            }
    }

    Options opt_;
    std::unique_ptr<VerilatedContext> context_ = std::make_unique<VerilatedContext>();
    texsim::timing::StageTiming timing_;
    int fifo_depth_ = 2;
    std::string scene_;
    int width_ = 0, height_ = 0;
    Counts counts_;
    std::map<std::string, int> reported_; // lines printed, per kind (MISMATCH, CYCLES)
    texsim::trace::Header header_;
    std::size_t stage_ = 0; // the lookup's stage in header_
    bool tracing_ = false;
    std::unique_ptr<Waves> waves_;
    std::vector<TraceRecord> records_[2]; // RTL, model
};

} // namespace

// A decimal option value, or exit 2 naming the option.
long number(const char* option, const char* text) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (*text == '\0' || *end != '\0' || v < 0 || v > 0x7fffffffL) {
        std::fprintf(stderr, "perspective_cosim: %s: bad value '%s' (a decimal integer)\n", option,
                     text);
        std::exit(2);
    }
    return v;
}

int main(int argc, char** argv) {
    Options opt;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has_value = i + 1 < argc;
        if (a == "--config" && has_value)
            opt.config = argv[++i];
        else if (a == "--seed" && has_value)
            opt.seed = std::uint32_t(number("--seed", argv[++i]));
        else if (a == "--max-report" && has_value)
            opt.max_report = int(number("--max-report", argv[++i]));
        else if (a == "--trace" && has_value)
            opt.trace = argv[++i];
        else if (a == "--vcd" && has_value)
            opt.vcd = argv[++i];
        else if (!a.empty() && a[0] != '-')
            opt.scenes.push_back(a);
        else {
            std::fprintf(stderr,
                         "perspective_cosim: unknown argument %s\nusage: perspective_cosim "
                         "[--config FILE] [--seed N] [--max-report N] [--trace PREFIX] "
                         "[--vcd PREFIX] SCENE...\n",
                         a.c_str());
            return 2;
        }
    }
    if (opt.scenes.empty() ||
        ((!opt.trace.empty() || !opt.vcd.empty()) && opt.scenes.size() != 1)) {
        std::fprintf(stderr, "perspective_cosim: %s\n",
                     opt.scenes.empty() ? "no scene given" : "--trace and --vcd take one scene");
        return 2;
    }
    Cosim cosim(opt);
    try {
        for (const std::string& s : opt.scenes)
            if (const int rc = cosim.run_scene(s); rc != 0) return rc;
    } catch (const texsim::InputError& e) {
        std::fprintf(stderr, "perspective_cosim: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "perspective_cosim: %s\n", e.what());
        return 1;
    }
    const Counts& c = cosim.counts();
    std::printf("perspective_cosim: %llu pixel passes, %llu mismatching fields, %llu cycle "
                "differences\n",
                (unsigned long long)c.pixels, (unsigned long long)c.field_mismatches,
                (unsigned long long)c.cycle_differences);
    return c.field_mismatches == 0 && c.cycle_differences == 0 && c.pixels > 0 ? 0 : 1;
}
