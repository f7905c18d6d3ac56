// The co-simulation harness (rtl/tb/cosim_harness.hpp): the handshake driving, the timing
// model beside the RTL, the comparisons, the traces and the waveforms, for every stage.
#include "cosim_harness.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <stdexcept>

#include "testbench/pending_file.hpp"
#include "texsim/config.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"
#include "timing/memory_model.hpp"
#include "timing/stage_timing.hpp"
#include "timing/tag_check.hpp"
#include "timing/texel_cache.hpp"
#include "timing/timed_fifo.hpp"
#include "timing/transaction_pool.hpp"
#include "timing/vcd_writer.hpp"
#include "tools/rtl_parameters.hpp"

namespace texsim::rtl {

std::uint64_t bits(std::int64_t v, int n) {
    return std::uint64_t(v) & (n >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << n) - 1);
}
std::int64_t sign_extend(std::uint64_t v, int n) {
    const std::uint64_t m = std::uint64_t(1) << (n - 1);
    return std::int64_t((bits(std::int64_t(v), n) ^ m) - m);
}

namespace {

struct Options {
    std::string config;
    std::uint32_t seed = 1;
    int max_report = 10;
    std::string trace; // PREFIX of the two traces, or empty
    std::string vcd;   // PREFIX of the two waveforms, or empty
    // --vcd-pixels FIRST:LAST: the waveforms' cycles, from the one pixel FIRST is accepted in
    // to the one pixel LAST is handed on in (scanline order: pixel (x, y) is y·width + x).
    bool vcd_pixels = false;
    std::uint64_t vcd_first = 0, vcd_last = 0;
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

const char* const kBindingNames[] = {"texture", "shape", "inside", "outside", "link0", "link1"};

// The waveforms' cycles without --vcd-pixels: the first ones of the pass.
constexpr std::uint64_t kVcdCycles = 1024;

// One side's handshakes in one cycle: the stage's input (0) and its output FIFO's consumer, the
// next stage's input (1), each with the pixel at its FIFO's head (x, y −1: none), and the fine
// level of the pixel a filter stage accepted (−1: none).
struct WaveCycle {
    bool valid[2] = {false, false}, ready[2] = {false, false};
    std::int64_t x[2] = {-1, -1}, y[2] = {-1, -1};
    int filter_level = -1;
};

// One side's waveform, recorded every cycle of the pass and written for a window of cycles
// under the timing model's VCD names (sim/timing/vcd_writer.cpp): scope `stage` (the stage's
// input) and scope `next` (its output FIFO's consumer), and `filter_level` for a filter stage
// (as the timing model's). Two VCD times a cycle.
class HandshakeWave {
public:
    explicit HandshakeWave(bool filter) : filter_(filter) {}
    // Scope k (0 the stage, 1 the next) at cycle t: the handshake and the head of `fifo`.
    void stage(std::uint64_t t, int k, bool valid, bool ready, const timing::TimedFifo& fifo,
               int width) {
        stage(t, k, valid, ready, fifo.has_entry(), fifo.has_entry() ? fifo.front().seq : 0, width);
    }
    // The same with the head given: pixel `seq`, when `head`.
    void stage(std::uint64_t t, int k, bool valid, bool ready, bool head, std::uint64_t seq,
               int width) {
        WaveCycle& c = at(t);
        c.valid[k] = valid;
        c.ready[k] = ready;
        c.x[k] = head ? std::int64_t(seq % std::uint64_t(width)) : -1;
        c.y[k] = head ? std::int64_t(seq / std::uint64_t(width)) : -1;
    }
    void filter_level(std::uint64_t t, int level) { at(t).filter_level = level; }
    // Cycles first … last (those recorded) into `vcd`, sealed (the caller publishes it).
    void write(timing::VcdWriter& vcd, const char* stage, const char* next, std::uint64_t first,
               std::uint64_t last) const {
        const int clk = timing::begin_texsim_scope(vcd);
        const timing::HandshakeWires wires[2] = {timing::add_handshake_wires(vcd, stage),
                                                 timing::add_handshake_wires(vcd, next)};
        const int level = filter_ ? vcd.add_wire("filter_level", 4) : -1;
        vcd.end_scope();
        vcd.end_definitions();
        for (std::uint64_t t = first; t <= last && t < cycles_.size(); ++t) {
            const WaveCycle& c = cycles_[t];
            vcd.set(2 * t, clk, 1);
            for (int k = 0; k < 2; ++k)
                timing::set_handshake(vcd, 2 * t, wires[k], c.valid[k], c.ready[k], c.x[k], c.y[k]);
            if (filter_)
                vcd.set(2 * t, level, std::uint64_t(c.filter_level < 0 ? 0xf : c.filter_level));
            vcd.set(2 * t + 1, clk, 0);
        }
        vcd.seal();
    }

private:
    WaveCycle& at(std::uint64_t t) {
        if (cycles_.size() <= t) cycles_.resize(std::size_t(t) + 1);
        return cycles_[std::size_t(t)];
    }
    bool filter_;
    std::vector<WaveCycle> cycles_;
};

// The two waveforms of --vcd, the cycles each pixel was accepted and handed on by either, the
// cycles run.
struct Waves {
    explicit Waves(bool filter) : rtl(filter), model(filter) {}
    HandshakeWave rtl, model;
    std::vector<std::uint64_t> accepted, handed_on; // the earlier of the two, the later
    std::uint64_t cycles = 0;
};

// The design's own signals of a pass (StageRtl::traces): where, and cycles first … last.
struct InternalTrace {
    std::string path;
    std::uint64_t first, last;
};

struct Counts {
    std::uint64_t pixels = 0, field_mismatches = 0, cycle_differences = 0;
    std::vector<std::uint64_t> tallies; // the model's hard cases covered
};

class Cosim {
public:
    Cosim(StageCosim& st, const Options& o)
        : st_(st), opt_(o), tallies_(st.tallies()), fields_(st.fields()) {
        counts_.tallies.assign(tallies_.size(), 0);
    }

    int run_scene(const std::string& scene_path) {
        texsim_model* model = nullptr;
        if (texsim_model_create(scene_path.c_str(),
                                opt_.config.empty() ? nullptr : opt_.config.c_str(),
                                &model) != TEXSIM_OK) {
            std::fprintf(stderr, "%s: %s\n", st_.tool(), texsim_last_error());
            return 2;
        }
        const std::unique_ptr<texsim_model, void (*)(texsim_model*)> owner(model,
                                                                           texsim_model_destroy);
        if (const int rc = check_parameters(model, scene_path); rc != 0) return rc;
        // The timing model's stages at the same knobs.
        Scene scene = load_scene(scene_path);
        if (!opt_.config.empty()) scene.hardware = load_config_file(opt_.config);
        timing_ = timing::stage_timing(scene.hardware);
        hardware_ = scene.hardware;
        fifo_depth_ = int(scene.hardware.timing_fifo_depth);

        texsim_scene_info info{};
        texsim_scene(model, &info);
        scene_ = scene_path;
        width_ = info.width;
        height_ = info.height;
        if (opt_.vcd_pixels && opt_.vcd_last >= std::uint64_t(width_) * std::uint64_t(height_)) {
            std::fprintf(stderr, "%s: %s: --vcd-pixels %llu:%llu: the frame has %llu pixels\n",
                         st_.tool(), scene_path.c_str(), (unsigned long long)opt_.vcd_first,
                         (unsigned long long)opt_.vcd_last,
                         (unsigned long long)(std::uint64_t(width_) * std::uint64_t(height_)));
            return 2;
        }
        const Counts before = counts_;
        int lookups = 0;
        header_ = trace::Header{};
        header_.model_version = TEXSIM_VERSION;
        header_.config_hash = config_hash(scene.hardware);
        header_.scene = scene_path;
        header_.width = width_;
        header_.height = height_;
        records_[0].clear();
        records_[1].clear();
        for (int object = 0; object < info.objects; ++object) {
            texsim_object_info oi{};
            texsim_object(model, object, &oi);
            if (!oi.plane) continue;
            for (int b = TEXSIM_TEXTURE; b <= TEXSIM_LINK1; ++b) {
                const texsim_binding binding = texsim_binding(b);
                if (!st_.open(model, object, binding, width_, height_))
                    continue; // the plane has no such lookup
                ++lookups;
                stage_ = header_.stages.size();
                header_.stages.push_back({std::string(st_.trace_stage()) + ".o" +
                                              std::to_string(object) + "." + kBindingNames[b],
                                          fields_});
                const Run runs[] = {{"free-running", 1.0, 1.0},
                                    {"random backpressure", 0.5, 0.5},
                                    {"heavy backpressure", 1.0, 0.25}};
                for (const Run& r : runs) {
                    tracing_ = !opt_.trace.empty() && &r == &runs[0];
                    const bool waves = !opt_.vcd.empty() && lookups == 1 && &r == &runs[1];
                    if (waves) waves_ = std::make_unique<Waves>(filter_stage());
                    run_lookup(model, object, binding, r, waves ? waves_.get() : nullptr);
                    if (waves) write_waves(model, object, binding, r);
                }
            }
        }
        if (!opt_.trace.empty()) write_traces();
        std::string hard;
        for (std::size_t i = 0; i < tallies_.size(); ++i)
            hard += (i ? ", " : "") + std::to_string(counts_.tallies[i] - before.tallies[i]) + " " +
                    tallies_[i];
        std::printf("%s: %s: %d lookups, %llu pixel passes (%s), %llu mismatching fields, %s\n",
                    st_.tool(), scene_path.c_str(), lookups,
                    (unsigned long long)(counts_.pixels - before.pixels), hard.c_str(),
                    (unsigned long long)(counts_.field_mismatches - before.field_mismatches),
                    cycles_text(counts_.cycle_differences - before.cycle_differences).c_str());
        return 0;
    }

    const Counts& counts() const { return counts_; }
    // "N cycle differences", or that the cycles were not compared.
    std::string cycles_text(std::uint64_t differences) const {
        return st_.cycles_compared() ? std::to_string(differences) + " cycle differences"
                                     : "cycles not compared (a memory the timing model lacks)";
    }

private:
    // The design's input is a filter stage's (the waveforms' filter_level: the RTL's side
    // knows the level of the pixel its input takes, not of one a filter inside takes).
    bool filter_stage() const {
        const std::vector<timing::StageKind> kinds = st_.kinds();
        return !kinds.empty() && kinds.front() == timing::StageKind::Filter;
    }

    // The two waveforms of the pass just run, for the window of --vcd-pixels (or its first
    // kVcdCycles cycles), and, where the build traces the design's own signals, those in the
    // same window from the pass run again (the same draws give the same cycles): all sealed,
    // then all published.
    void write_waves(texsim_model* model, int object, texsim_binding binding, const Run& run) {
        std::uint64_t first = 0, last = kVcdCycles - 1;
        if (opt_.vcd_pixels) {
            first = waves_->accepted[std::size_t(opt_.vcd_first)];
            last = waves_->handed_on[std::size_t(opt_.vcd_last)];
        }
        timing::VcdWriter rtl(opt_.vcd + ".rtl.vcd"), model_vcd(opt_.vcd + ".model.vcd");
        waves_->rtl.write(rtl, st_.stage(), st_.next_stage(), first, last);
        waves_->model.write(model_vcd, st_.stage(), st_.next_stage(), first, last);
        std::unique_ptr<PendingFile> internal;
        if (design_traces_) {
            internal = std::make_unique<PendingFile>(opt_.vcd + ".internal.vcd");
            const InternalTrace window{internal->tmp(), first, std::min(last, waves_->cycles)};
            run_lookup(model, object, binding, run, nullptr, &window);
        }
        rtl.publish();
        model_vcd.publish();
        if (internal) internal->publish();
    }

    // Each parameter of the build against the knob it stands for: 0, or 2 after the message.
    int check_parameters(texsim_model* model, const std::string& scene_path) const {
        const std::string built = st_.parameters();
        for (std::size_t at = 0; at < built.size();) {
            std::size_t end = built.find(',', at);
            if (end == std::string::npos) end = built.size();
            const std::string item = built.substr(at, end - at);
            at = end + 1;
            const std::size_t eq = item.find('=');
            const std::string name = item.substr(0, eq);
            const char* knob = knob_of(name);
            if (eq == std::string::npos || !knob)
                throw std::logic_error("built with parameter '" + item +
                                       "', which no knob stands for (rtl_parameters.hpp)");
            const long long value = std::stoll(item.substr(eq + 1));
            std::int64_t v = 0;
            if (texsim_knob(model, knob, &v) != TEXSIM_OK || v != value) {
                std::fprintf(stderr,
                             "%s: %s: %s is %lld, the RTL was built with %s=%lld "
                             "(rtl/CMakeLists.txt)\n",
                             st_.tool(), scene_path.c_str(), knob, (long long)v, name.c_str(),
                             value);
                return 2;
            }
        }
        return 0;
    }

    // Both sides' records in scanline order, a pixel's lookups in scene order.
    void write_traces() {
        const char* const side[] = {".rtl.trace", ".model.trace"};
        std::vector<trace::Writer> writers;
        for (int k = 0; k < 2; ++k) {
            std::sort(records_[k].begin(), records_[k].end());
            writers.emplace_back(opt_.trace + side[k], header_);
            for (const TraceRecord& r : records_[k])
                writers.back().write(r.x, r.y, r.stage, r.bits);
            writers.back().seal();
        }
        for (auto& w : writers) w.publish();
    }

    // One line of kind `what` (MISMATCH, CYCLES), the first max_report of each: text() makes it
    // only then (a planted fault gives tens of thousands).
    template <class Text>
    void report(const char* what, Text text) {
        if (reported_[what]++ < opt_.max_report)
            std::printf("%s: %s: %s %s\n", st_.tool(), scene_.c_str(), what, text().c_str());
    }

    std::string lookup_name(int object, texsim_binding binding) const {
        return "object " + std::to_string(object) + " binding " + std::to_string(int(binding));
    }

    // One pass of a lookup's pixels; `internal`: a second pass of the same draws that only
    // writes the design's own signals for a window of cycles (nothing checked or counted).
    void run_lookup(texsim_model* model, int object, texsim_binding binding, const Run& run,
                    Waves* waves, const InternalTrace* internal = nullptr) {
        using namespace timing;
        const std::unique_ptr<StageRtl> rtl = st_.open(model, object, binding, width_, height_);
        const std::uint64_t n = std::uint64_t(width_) * std::uint64_t(height_);
        // The pixels' cycles: accepted by the stage, handed on (RTL and timing model).
        std::vector<std::uint64_t> rtl_in(n), rtl_out(n), model_in(n), model_out(n);
        TimedFifo rtl_src(fifo_depth_), rtl_dst(fifo_depth_);
        // The timing model's stages: FIFO k feeds stage k, the last FIFO takes the last
        // stage's output.
        const std::vector<StageKind> kinds = st_.kinds();
        std::vector<std::unique_ptr<TimedFifo>> fifos;
        std::vector<std::unique_ptr<PipeStage>> stages;
        // Before a texel read stage, as in the timing model, its tag check (with the texel
        // cache and the memory behind it) fed by a FIFO, and the fragment FIFO it fills.
        std::size_t read_at = kinds.size();
        for (std::size_t k = 1; k < kinds.size(); ++k)
            if (kinds[k] == StageKind::TexelRead) read_at = k;
        const bool tagged = read_at < kinds.size();
        for (std::size_t k = 0; k <= kinds.size(); ++k)
            fifos.push_back(std::make_unique<TimedFifo>(
                tagged && k == read_at ? timing_.fragment_fifo : fifo_depth_));
        std::unique_ptr<TimedFifo> tag_in;
        std::unique_ptr<TexelCache> cache;
        std::unique_ptr<MemoryModel> memory;
        std::unique_ptr<TagCheck> tag;
        if (tagged) {
            tag_in = std::make_unique<TimedFifo>(fifo_depth_);
            const int line_bytes = int(hardware_.cache_line_bytes);
            cache = std::make_unique<TexelCache>(hardware_.cache_size_kib * 1024,
                                                 int(hardware_.cache_ways), line_bytes);
            memory = std::make_unique<MemoryModel>(timing_.memory_latency, timing_.line_transfer,
                                                   timing_.max_outstanding, line_bytes);
            st_.warm(*cache);
            tag = std::make_unique<TagCheck>(timing_, tag_in.get(), fifos[read_at].get(),
                                             cache.get(), memory.get());
        }
        const bool filter = filter_stage(); // the waveforms' filter_level
        bool per_pixel = false;             // some stage's cycles depend on the pixel's work
        for (std::size_t k = 0; k < kinds.size(); ++k) {
            TimedFifo* out = tagged && k + 1 == read_at ? tag_in.get() : fifos[k + 1].get();
            stages.push_back(std::make_unique<PipeStage>("stage" + std::to_string(k), kinds[k],
                                                         timing_, fifos[k].get(), out));
            per_pixel = per_pixel || stages.back()->work() != PipeStage::Work::Fixed;
        }
        TimedFifo& model_src = *fifos.front();
        TimedFifo& model_dst = *fifos.back();
        // The pixels the timing model's stages read their work from: all of the lookup's (none
        // retires from it), or none when every stage's cycles are fixed.
        TransactionPool pool(per_pixel ? n + 1 : 1);
        std::mt19937 rng(opt_.seed ^ std::uint32_t(object * 131 + int(binding)));
        std::bernoulli_distribution offer(run.offer), take(run.take);
        std::uint64_t rtl_next = 0, model_next = 0, rtl_done = 0, model_done = 0;
        std::uint64_t model_accepted = 0;
        const auto no_retire = [](std::uint64_t, std::uint64_t) {};
        const std::uint64_t limit = 64 * (n + 64) + 1000;
        design_traces_ = rtl->traces();
        if (internal) rtl->trace_open(internal->path);
        std::uint64_t t_end = 0; // the cycles run
        for (std::uint64_t t = 0; (rtl_done < n || model_done < n) && t < limit; ++t) {
            t_end = t + 1;
            // The producer and the consumer: one draw each per cycle, for both.
            const bool o = offer(rng), k = take(rng);
            const bool vcd = waves != nullptr;
            if (vcd) {
                waves->rtl.stage(t, 1, rtl_dst.can_pop(t), k, rtl_dst, width_);
                waves->model.stage(t, 1, model_dst.can_pop(t), k, model_dst, width_);
            }
            if (o && rtl_next < n && rtl_src.can_push(t)) rtl_src.push({rtl_next++, t + 1}, t);
            if (o && model_next < n && model_src.can_push(t)) {
                if (per_pixel) issue(pool, model_next, stages);
                model_src.push({model_next++, t + 1}, t);
            }
            if (k && rtl_dst.can_pop(t)) rtl_dst.pop(t);
            if (k && model_dst.can_pop(t)) model_dst.pop(t);

            // The RTL's cycle t: the handshakes, then the clock edge.
            const bool in_valid = rtl_src.can_pop(t);
            const bool out_ready = rtl_dst.can_push(t);
            rtl->drive(in_valid, in_valid ? rtl_src.front().seq : 0, out_ready);
            // The design's signals: its inputs applied with the clock low (VCD time 2t + 1), then
            // after the clock's rise into cycle t + 1 (2t + 2), as the handshake waveforms' clock.
            const bool dump = internal && t >= internal->first && t <= internal->last;
            if (dump) rtl->trace_dump(2 * t + 1);
            if (vcd) waves->rtl.stage(t, 0, in_valid, rtl->in_ready(), rtl_src, width_);
            if (rtl->out_valid() && out_ready) {
                if (!internal) check_output(model, object, binding, *rtl, rtl_done);
                rtl_out[rtl_done] = t;
                rtl_dst.push({rtl_done++, t + 1}, t);
            }
            if (in_valid && rtl->in_ready()) {
                const std::uint64_t seq = rtl_src.pop(t).seq;
                rtl_in[seq] = t;
                if (vcd && filter) {
                    PixelWork w;
                    st_.work(seq, w);
                    waves->rtl.filter_level(t, w.level);
                }
            }
            rtl->rise();
            if (dump) rtl->trace_dump(2 * t + 2);

            // The timing model's cycle t (the head's x, y taken before the step pops it). Its
            // FIFOs' registered flags make the stages' order within a cycle irrelevant.
            // Downstream first, as TimingModel::run: the tag check pushes an entry whose texels
            // are in already visible at once, which the read stage takes from the next cycle.
            const FifoEntry head = model_src.has_entry() ? model_src.front() : FifoEntry{};
            const bool had = model_src.has_entry();
            for (std::size_t k = stages.size(); k-- > 0;) {
                StageSignals sig;
                CycleSignals cycle;
                if (tag && k + 1 == read_at) tag->step<false>(t, pool, nullptr, nullptr);
                const PipeStage::Work work = stages[k]->work();
                const int did =
                    work == PipeStage::Work::Passes
                        ? stages[k]->step<true, PipeStage::Work::Passes, false>(t, pool, no_retire,
                                                                                &sig, &cycle)
                    : work == PipeStage::Work::Lines
                        ? stages[k]->step<true, PipeStage::Work::Lines, false>(t, pool, no_retire,
                                                                               &sig, &cycle)
                        : stages[k]->step<true, PipeStage::Work::Fixed, false>(t, pool, no_retire,
                                                                               &sig, &cycle);
                if (k == 0 && vcd)
                    waves->model.stage(t, 0, sig.valid, sig.ready, had, head.seq, width_);
                if (vcd && kinds[k] == StageKind::Filter)
                    waves->model.filter_level(t, cycle.filter_level);
                if (k == 0 && (did & PipeStage::kPopped)) model_in[model_accepted++] = t;
                if (k + 1 == stages.size() && (did & PipeStage::kPushed))
                    model_out[model_done++] = t;
            }
        }
        if (internal) {
            rtl->trace_close();
            return;
        }
        if (waves) {
            waves->cycles = t_end;
            waves->accepted.resize(n);
            waves->handed_on.resize(n);
            for (std::uint64_t i = 0; i < n; ++i) {
                waves->accepted[i] = std::min(rtl_in[i], model_in[i]);
                waves->handed_on[i] = std::max(rtl_out[i], model_out[i]);
            }
        }
        if (!st_.cycles_compared()) return;
        compare_cycles(object, binding, run, "accepted", rtl_in, model_in, n, model_accepted);
        compare_cycles(object, binding, run, "handed on", rtl_out, model_out, rtl_done, model_done);
        // Free-running, FIFOs of two or more entries sustain one pixel a cycle (one entry: one
        // every two cycles, docs/timing.md), so the stages' own latency and II show. Not with
        // a texel memory: its misses' latency is the cache's, and stages of different rates
        // decouple through the FIFOs (the cycle-by-cycle comparison above is the check).
        if (run.offer == 1.0 && run.take == 1.0 && fifo_depth_ >= 2 && !tagged)
            check_free_running(object, binding, rtl_in, rtl_out, n, stages);
    }

    // Pixel `seq` into the pool as the timing model issues it (TimingModel's raster): its work
    // and the filter's II from it.
    void issue(timing::TransactionPool& pool, std::uint64_t seq,
               const std::vector<std::unique_ptr<timing::PipeStage>>& stages) const {
        timing::TimedPixel& x = pool.fresh_next();
        x.x = int(seq % std::uint64_t(width_));
        x.y = int(seq / std::uint64_t(width_));
        st_.work(seq, x.work);
        x.filter_ii = 1;
        x.filter_extra_latency = 0;
        x.lines_ii = timing_.lines_interval(x.work.lines.size()); // the tag check's and read's
        for (const auto& s : stages)
            if (s->work() == timing::PipeStage::Work::Passes) x.filter_ii = s->interval(x.work);
        pool.commit_next();
    }

    // The cycles in which the RTL and the timing model did `what` with each pixel.
    void compare_cycles(int object, texsim_binding binding, const Run& run, const char* what,
                        const std::vector<std::uint64_t>& rtl_out,
                        const std::vector<std::uint64_t>& model_out, std::uint64_t rtl_done,
                        std::uint64_t model_done) {
        if (rtl_done != model_done) {
            ++counts_.cycle_differences;
            report("CYCLES", [&] {
                return lookup_name(object, binding) + " (" + run.regime + "): the RTL " + what +
                       " " + std::to_string(rtl_done) + " pixels, the timing model " +
                       std::to_string(model_done);
            });
            return;
        }
        for (std::uint64_t i = 0; i < rtl_done; ++i)
            if (rtl_out[i] != model_out[i]) {
                ++counts_.cycle_differences;
                report("CYCLES", [&] {
                    return lookup_name(object, binding) + " (" + run.regime + ") pixel (" +
                           std::to_string(i % std::uint64_t(width_)) + ", " +
                           std::to_string(i / std::uint64_t(width_)) + ") " + what + " in cycle " +
                           std::to_string(rtl_out[i]) + " by the RTL, " +
                           std::to_string(model_out[i]) + " by the timing model";
                });
            }
    }

    // Without backpressure every pixel takes exactly the stages' latencies for its work (each
    // FIFO between two stages adds none: a stage pushes in its latency's last cycle, the next
    // accepts in the cycle after), and follows the one before it by that one's initiation
    // interval (1, or the filter's for its passes: the input FIFO then holds the next pixel).
    void check_free_running(int object, texsim_binding binding,
                            const std::vector<std::uint64_t>& in,
                            const std::vector<std::uint64_t>& out, std::uint64_t n,
                            const std::vector<std::unique_ptr<timing::PipeStage>>& stages) {
        timing::PixelWork w;
        int interval = 1; // the previous pixel's
        for (std::uint64_t i = 0; i < n; ++i) {
            w.clear();
            st_.work(i, w);
            std::uint64_t latency = 0;
            for (const auto& s : stages) latency += std::uint64_t(s->latency(w));
            const bool late = out[i] + 1 - in[i] != latency;
            const bool gap = i > 0 && in[i] != in[i - 1] + std::uint64_t(interval);
            if (late || gap) {
                ++counts_.cycle_differences;
                report("CYCLES", [&] {
                    return lookup_name(object, binding) + " pixel " + std::to_string(i) +
                           ": latency " + std::to_string(out[i] + 1 - in[i]) + " (timing model " +
                           std::to_string(latency) + "), accepted " +
                           std::to_string(i > 0 ? in[i] - in[i - 1] : 1) +
                           " cycles after the previous (II " + std::to_string(interval) + ")";
                });
            }
            interval = 1;
            for (const auto& s : stages) interval = std::max(interval, s->interval(w));
        }
    }

    void check_output(texsim_model* model, int object, texsim_binding binding, const StageRtl& rtl,
                      std::uint64_t seq) {
        const int x = int(seq % std::uint64_t(width_)), y = int(seq / std::uint64_t(width_));
        // Buffers kept from pixel to pixel (an allocation per pixel is most of the time under
        // the sanitizers' malloc unwinding).
        std::vector<std::int64_t>& got = got_;
        std::vector<std::int64_t>& want = want_;
        got.assign(fields_.size(), 0);
        want.assign(fields_.size(), 0);
        rtl.outputs(got.data());
        const unsigned hard = st_.expected(model, object, binding, x, y, want.data());
        ++counts_.pixels;
        for (std::size_t i = 0; i < tallies_.size(); ++i) counts_.tallies[i] += hard >> i & 1;
        if (tracing_) {
            std::vector<std::uint64_t> r, m;
            for (std::size_t i = 0; i < fields_.size(); ++i) {
                r.push_back(std::uint64_t(got[i]) & fields_[i].mask());
                m.push_back(std::uint64_t(want[i]) & fields_[i].mask());
            }
            records_[0].push_back({y, x, stage_, r});
            records_[1].push_back({y, x, stage_, m});
        }
        for (std::size_t i = 0; i < fields_.size(); ++i)
            if (got[i] != want[i]) {
                ++counts_.field_mismatches;
                report("MISMATCH", [&] {
                    char text[256];
                    std::snprintf(text, sizeof text,
                                  "object %d binding %d pixel (%d, %d) field %s.%s: rtl %lld "
                                  "(0x%llx), model %lld (0x%llx)",
                                  object, int(binding), x, y, st_.output_stage(),
                                  fields_[i].name.c_str(), (long long)got[i],
                                  (unsigned long long)got[i], (long long)want[i],
                                  (unsigned long long)want[i]);
                    return std::string(text);
                });
            }
    }

    StageCosim& st_;
    Options opt_;
    std::vector<std::string> tallies_;
    std::vector<trace::FieldSpec> fields_;
    timing::StageTiming timing_;
    HardwareConfig hardware_;
    int fifo_depth_ = 2;
    std::string scene_;
    int width_ = 0, height_ = 0;
    Counts counts_;
    std::map<std::string, int> reported_; // lines printed, per kind (MISMATCH, CYCLES)
    trace::Header header_;
    std::size_t stage_ = 0; // the lookup's stage in header_
    bool tracing_ = false;
    std::unique_ptr<Waves> waves_;
    bool design_traces_ = false;          // the last pass's design has its own signals traced
    std::vector<TraceRecord> records_[2]; // RTL, model
    std::vector<std::int64_t> got_, want_;
};

// A decimal option value, or exit 2 naming the option.
long number(const char* tool, const char* option, const char* text) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (*text == '\0' || *end != '\0' || v < 0 || v > 0x7fffffffL) {
        std::fprintf(stderr, "%s: %s: bad value '%s' (a decimal integer)\n", tool, option, text);
        std::exit(2);
    }
    return v;
}

} // namespace

int cosim_main(StageCosim& stage, int argc, char** argv) {
    const char* tool = stage.tool();
    Options opt;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has_value = i + 1 < argc;
        if (a == "--config" && has_value)
            opt.config = argv[++i];
        else if (a == "--seed" && has_value)
            opt.seed = std::uint32_t(number(tool, "--seed", argv[++i]));
        else if (a == "--max-report" && has_value)
            opt.max_report = int(number(tool, "--max-report", argv[++i]));
        else if (a == "--trace" && has_value)
            opt.trace = argv[++i];
        else if (a == "--vcd" && has_value)
            opt.vcd = argv[++i];
        else if (a == "--vcd-pixels" && has_value) {
            const std::string w = argv[++i];
            const std::size_t colon = w.find(':');
            opt.vcd_pixels = true;
            const std::string first = colon == std::string::npos ? "" : w.substr(0, colon);
            const std::string last = colon == std::string::npos ? "" : w.substr(colon + 1);
            opt.vcd_first = std::uint64_t(number(tool, "--vcd-pixels", first.c_str()));
            opt.vcd_last = std::uint64_t(number(tool, "--vcd-pixels", last.c_str()));
            if (opt.vcd_first > opt.vcd_last) {
                std::fprintf(stderr,
                             "%s: --vcd-pixels: bad value '%s' (FIRST:LAST, FIRST <= LAST)\n", tool,
                             w.c_str());
                return 2;
            }
        } else if (!a.empty() && a[0] != '-')
            opt.scenes.push_back(a);
        else {
            std::fprintf(
                stderr,
                "%s: unknown argument %s\nusage: %s [--config FILE] [--seed N] "
                "[--max-report N] [--trace PREFIX] [--vcd PREFIX [--vcd-pixels FIRST:LAST]] "
                "SCENE...\n",
                tool, a.c_str(), tool);
            return 2;
        }
    }
    if (opt.vcd_pixels && opt.vcd.empty()) {
        std::fprintf(stderr, "%s: --vcd-pixels needs --vcd\n", tool);
        return 2;
    }
    if (opt.scenes.empty() ||
        ((!opt.trace.empty() || !opt.vcd.empty()) && opt.scenes.size() != 1)) {
        std::fprintf(stderr, "%s: %s\n", tool,
                     opt.scenes.empty() ? "no scene given" : "--trace and --vcd take one scene");
        return 2;
    }
    Cosim cosim(stage, opt);
    try {
        for (const std::string& s : opt.scenes)
            if (const int rc = cosim.run_scene(s); rc != 0) return rc;
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", tool, e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", tool, e.what());
        return 1;
    }
    const Counts& c = cosim.counts();
    std::printf("%s: %llu pixel passes, %llu mismatching fields, %s\n", tool,
                (unsigned long long)c.pixels, (unsigned long long)c.field_mismatches,
                cosim.cycles_text(c.cycle_differences).c_str());
    return c.field_mismatches == 0 && c.cycle_differences == 0 && c.pixels > 0 ? 0 : 1;
}

} // namespace texsim::rtl
