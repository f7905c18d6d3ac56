// Co-simulation of the address → memory → filter chain (rtl/chain/texsim_addr_filter.sv) with
// the model (docs/rtl.md), through the shared harness (rtl/tb/cosim_harness.hpp): the Verilated
// chain loaded with each plane lookup's address constants, filter and border colour, every
// pixel (x, y) offered with the u, v, levels and γ the model's perspective and LOD stages give
// it, and its texel memory port served here from the model's texture image
// (texsim_texture_words) at the timing model's latency per lookup: the requests go through the
// timing model's own tag check, texel cache and memory (TagCheck, TexelCache, MemoryModel at
// the configuration's knobs, a cold cache at each pass), which decide the cycle each request is
// accepted (its tag check done) and the cycle its texels are there. What leaves is compared
// with the model: the eight word addresses and the fetch mask the chain put on the port against
// the model's address stage (texsim_address), and the filtered colour against the model's
// fetch and filter on that address (texsim_filter); the cycles against the timing model's
// address stage, tag check, fragment FIFO, texel read and filter stages. Traces: one stage
// addr_filter.oOBJECT.BINDING per lookup. Waveforms: texsim.address (the chain's input) and
// texsim.contour (its output FIFO's consumer).
//
// With --memory-latency N the port is served by a memory of a fixed latency instead
// (FixedLatencyMemory), compared cycle for cycle with the timing model's warm cache at N = 1.
//
//   addr_filter_cosim [--memory-latency N] [--config FILE] [--seed N] [--max-report N]
//                     [--trace PREFIX] [--vcd PREFIX [--vcd-pixels FIRST:LAST]] SCENE...
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <verilated.h>

#include "Vtexsim_addr_filter.h"
#include "cosim_harness.hpp"
#include "stage_ports.hpp"
#include "texsim/config.hpp"
#include "texsim/error.hpp"
#include "timing/memory_model.hpp"
#include "timing/stage_timing.hpp"
#include "timing/tag_check.hpp"
#include "timing/texel_cache.hpp"
#include "timing/timed_fifo.hpp"
#include "timing/transaction_pool.hpp"

namespace {

using texsim::rtl::bits;
using texsim::rtl::model_front;
using texsim::rtl::ModelFront;
using texsim::rtl::throw_on_error;

// A pixel's inputs (the perspective and LOD stages' outputs) and the model's address for it.
struct ChainPixel {
    std::int32_t u_raw, v_raw;
    texsim_lod_out lod;
    texsim_address_out address;
};

// What the chain put on the request port for one pixel, and what the memory returned.
struct Request {
    std::array<std::uint32_t, 8> word{}; // texel k's word address (fine 0 … 3, coarse 4 … 7)
    std::uint8_t fetch = 0;              // bit k: texel k read
    std::array<std::uint32_t, 8> data{}; // the image's word there (0 where not read)
};

// The lookup's texture image (the model's), and the knobs of its memory.
struct TexelImage {
    std::vector<std::uint32_t> words;
    texsim::HardwareConfig hardware;
};

// Texel k's line (TextureMemory: byte address / cache.line_bytes; the lookup's texture alone,
// at address 0), for the texels read, fine first: the lines a tag check looks up, in order.
void add_lines(const std::array<std::uint32_t, 8>& word, unsigned fetch, int line_bytes,
               texsim::timing::LineList& lines) {
    for (int k = 0; k < 8; ++k)
        if (fetch >> k & 1)
            lines.add_distinct(std::uint64_t(word[std::size_t(k)]) * 4 / std::uint64_t(line_bytes));
}

// What serves the chain's memory port (docs/rtl.md): each cycle, before the chain's logic
// settles, the response it may take (the oldest accepted request's texels, once they are
// there); then, with the request port as it settled, whether the request is accepted; then,
// if the chain took the response, taken().
class TexelMemory {
public:
    virtual ~TexelMemory() = default;
    virtual bool response(std::uint64_t t, std::array<std::uint32_t, 8>& data) const = 0;
    virtual bool request(std::uint64_t t, bool valid, const std::array<std::uint32_t, 8>& word,
                         unsigned fetch) = 0;
    virtual void taken(std::uint64_t t) = 0;
    // The k-th request, if the chain made it; whether all its lines hit.
    const Request* at(std::uint64_t k) const {
        return k < requests_.size() ? &requests_[std::size_t(k)] : nullptr;
    }
    virtual bool all_hits(std::uint64_t k) const = 0;

protected:
    // A new request's record: its texels from the image (0 where not read, or past the image).
    const Request& record(const TexelImage& image, const std::array<std::uint32_t, 8>& word,
                          unsigned fetch) {
        Request r;
        r.word = word;
        r.fetch = std::uint8_t(fetch);
        for (std::size_t k = 0; k < 8; ++k)
            if ((fetch >> k & 1) && word[k] < image.words.size()) r.data[k] = image.words[word[k]];
        requests_.push_back(r);
        return requests_.back();
    }
    std::vector<Request> requests_;
};

// The memory port served by the timing model's tag check, cache and memory: a request is
// accepted in the cycle its tag check is done, its texels are there from the cycle its fragment
// FIFO entry is visible, and the response is taken in order.
class TimedTexelMemory final : public TexelMemory {
public:
    TimedTexelMemory(std::shared_ptr<const TexelImage> image, std::size_t pixels)
        : image_(std::move(image)), timing_(texsim::timing::stage_timing(image_->hardware)),
          fragments_(timing_.fragment_fifo),
          cache_(image_->hardware.cache_size_kib * 1024, int(image_->hardware.cache_ways),
                 int(image_->hardware.cache_line_bytes)),
          memory_(timing_.memory_latency, timing_.line_transfer, timing_.max_outstanding,
                  int(image_->hardware.cache_line_bytes)),
          tag_(timing_, &requests_in_, &fragments_, &cache_, &memory_), pool_(pixels + 1) {}

    bool response(std::uint64_t t, std::array<std::uint32_t, 8>& data) const override {
        if (!fragments_.can_pop(t)) return false;
        data = requests_[std::size_t(fragments_.front().seq)].data;
        return true;
    }
    bool request(std::uint64_t t, bool valid, const std::array<std::uint32_t, 8>& word,
                 unsigned fetch) override {
        if (valid && !pending_) {
            // A new request: its texels from the image, its lines to the tag check.
            texsim::timing::TimedPixel& x = pool_.fresh_next();
            add_lines(word, fetch, int(image_->hardware.cache_line_bytes), x.work.lines);
            x.lines_ii = timing_.lines_interval(x.work.lines.size());
            pool_.commit_next();
            requests_in_.push({requests_.size(), t}, t);
            record(*image_, word, fetch);
            pending_ = true;
        }
        if (tag_.step<false>(t, pool_, nullptr, nullptr) & texsim::timing::TagCheck::kPushed) {
            pending_ = false;
            return true;
        }
        return false;
    }
    void taken(std::uint64_t t) override { fragments_.pop(t); }
    bool all_hits(std::uint64_t k) const override { return pool_.at(k).all_hits; }

private:
    std::shared_ptr<const TexelImage> image_;
    texsim::timing::StageTiming timing_;
    texsim::timing::TimedFifo requests_in_{1}; // the request being checked
    texsim::timing::TimedFifo fragments_;      // accepted, in order, visible when the texels are
    texsim::timing::TexelCache cache_;
    texsim::timing::MemoryModel memory_;
    texsim::timing::TagCheck tag_;
    texsim::timing::TransactionPool pool_;
    bool pending_ = false; // a request given to the tag check and not yet accepted
};

// A memory of a fixed latency, as an architect's own model would serve the port: a request is
// accepted after a tag array of cache.ports lines a cycle has looked up its distinct lines
// (max(1, ⌈lines / ports⌉) cycles from the first cycle it is presented), and its texels are
// there `latency` cycles after it was accepted; every lookup hits. Not the timing model's code:
// at latency 1 it is what the timing model does with a cache that holds the whole image (a
// warm cache: the texels are usable the cycle after the tag check), which the co-simulation
// then checks cycle for cycle.
class FixedLatencyMemory final : public TexelMemory {
public:
    FixedLatencyMemory(std::shared_ptr<const TexelImage> image, int latency)
        : image_(std::move(image)), latency_(std::uint64_t(latency)) {}
    bool response(std::uint64_t t, std::array<std::uint32_t, 8>& data) const override {
        if (head_ == ready_.size() || ready_[head_] > t) return false;
        data = requests_[head_].data;
        return true;
    }
    bool request(std::uint64_t t, bool valid, const std::array<std::uint32_t, 8>& word,
                 unsigned fetch) override {
        if (!valid) return false;
        if (!pending_) {
            texsim::timing::LineList lines;
            add_lines(word, fetch, int(image_->hardware.cache_line_bytes), lines);
            const int ports = int(image_->hardware.cache_ports);
            accept_at_ = t + std::uint64_t(std::max(1, (lines.size() + ports - 1) / ports)) - 1;
            record(*image_, word, fetch);
            pending_ = true;
        }
        if (t < accept_at_) return false;
        ready_.push_back(t + latency_);
        pending_ = false;
        return true;
    }
    void taken(std::uint64_t) override { ++head_; }
    bool all_hits(std::uint64_t) const override { return true; }

private:
    std::shared_ptr<const TexelImage> image_;
    std::uint64_t latency_;
    std::vector<std::uint64_t> ready_; // per accepted request, the cycle its texels are there
    std::size_t head_ = 0;             // the oldest request not taken
    bool pending_ = false;             // a request presented and not yet accepted
    std::uint64_t accept_at_ = 0;
};

// The chain's fields: the request port's (the address stage's addresses, as words), then the
// filter's (as trilinear_cosim's).
std::vector<texsim::trace::FieldSpec> chain_fields() {
    using texsim::trace::FieldSpec;
    std::vector<FieldSpec> f;
    for (const char* l : {"f", "c"})
        for (int k = 0; k < 4; ++k)
            f.push_back(FieldSpec{std::string(l) + "_word" + std::to_string(k), 32, 0, false});
    f.push_back(FieldSpec{"fetch", 8, 0, false});
    for (const char* c : {"r", "g", "b", "t"}) f.push_back(FieldSpec{c, 8, 0, false});
    for (const char* c : {"r", "g", "b", "t"})
        f.push_back(FieldSpec{std::string(c) + "_unrounded", 8, 8, false});
    return f;
}
constexpr int kRequestFields = 9;

class ChainRtl final : public texsim::rtl::StageRtl {
public:
    ChainRtl(const texsim_address_constants& c, const texsim_filter_constants& fc,
             std::shared_ptr<const std::vector<ChainPixel>> pixels,
             std::unique_ptr<TexelMemory> memory)
        : top_(std::make_unique<Vtexsim_addr_filter>(context_.get(), "texsim")),
          pixels_(std::move(pixels)), memory_(std::move(memory)) {
        texsim::rtl::load_address_setup(*top_, c);
        top_->setup_border = std::uint32_t(fc.border[0]) | std::uint32_t(fc.border[1]) << 8 |
                             std::uint32_t(fc.border[2]) << 16 | std::uint32_t(fc.border[3]) << 24;
        top_->mem_req_ready = 0;
        top_->mem_rsp_valid = 0;
        texsim::rtl::reset(*top_);
    }
    ~ChainRtl() override { top_->final(); }
    void drive(bool in_valid, std::uint64_t seq, bool out_ready) override {
        const ChainPixel& p = (*pixels_)[in_valid ? seq : 0];
        top_->clk = 0;
        top_->in_valid = in_valid;
        texsim::rtl::drive_address_inputs(*top_, p.u_raw, p.v_raw, p.lod);
        top_->out_ready = out_ready;
        // The memory's side of cycle t: the response first (it does not depend on this cycle's
        // request), then whether the request the chain settled on is accepted.
        std::array<std::uint32_t, 8> data{};
        const bool response = memory_->response(t_, data);
        top_->mem_rsp_valid = response;
        for (int k = 0; k < 8; ++k) top_->mem_rsp_data[k] = data[std::size_t(k)];
        top_->mem_req_ready = 0;
        top_->eval();
        std::array<std::uint32_t, 8> word{};
        for (int k = 0; k < 8; ++k) word[std::size_t(k)] = top_->mem_req_word[k];
        if (memory_->request(t_, top_->mem_req_valid, word, top_->mem_req_fetch)) {
            top_->mem_req_ready = 1;
            top_->eval();
        }
        if (response && top_->mem_rsp_ready) memory_->taken(t_);
        handing_ = top_->out_valid && out_ready;
    }
    bool in_ready() const override { return top_->in_ready; }
    bool out_valid() const override { return top_->out_valid; }
    void outputs(std::int64_t* f) const override {
        // The pixel handed on is the handed_-th: its request (in order) and the filter's output.
        const Request* r = memory_->at(handed_);
        for (int k = 0; k < 8; ++k) f[k] = r ? std::int64_t(r->word[std::size_t(k)]) : -1;
        f[8] = r ? r->fetch : -1;
        for (int c = 0; c < 4; ++c) {
            f[kRequestFields + c] = std::int64_t(top_->out_rgba >> (8 * c) & 0xff);
            f[kRequestFields + 4 + c] = std::int64_t(top_->out_unrounded >> (16 * c) & 0xffff);
        }
    }
    void rise() override {
        top_->clk = 1;
        top_->eval();
        handed_ += handing_ ? 1 : 0;
        ++t_;
    }
    const TexelMemory& memory() const { return *memory_; }

private:
    std::unique_ptr<VerilatedContext> context_ = std::make_unique<VerilatedContext>();
    std::unique_ptr<Vtexsim_addr_filter> top_;
    std::shared_ptr<const std::vector<ChainPixel>> pixels_; // per pixel, scanline order
    std::unique_ptr<TexelMemory> memory_;
    std::uint64_t t_ = 0;      // the cycle drive() is in
    bool handing_ = false;     // a pixel leaves in this cycle
    std::uint64_t handed_ = 0; // pixels handed on before this cycle
};

class AddrFilterCosim final : public texsim::rtl::StageCosim {
public:
    // 0: the timing model's memory; else a fixed latency (FixedLatencyMemory).
    explicit AddrFilterCosim(int fixed_latency) : fixed_latency_(fixed_latency) {}
    const char* tool() const override { return "addr_filter_cosim"; }
    const char* stage() const override { return "address"; }
    const char* next_stage() const override { return "contour"; }
    const char* trace_stage() const override { return "addr_filter"; }
    // The timing model's tag check and fragment FIFO sit before the texel read (the harness).
    std::vector<texsim::timing::StageKind> kinds() const override {
        using texsim::timing::StageKind;
        return {StageKind::Address, StageKind::TexelRead, StageKind::Filter};
    }
    const char* output_stage() const override { return "addr_filter"; }
    const char* parameters() const override { return RTL_PARAMETERS; }
    std::vector<texsim::trace::FieldSpec> fields() const override { return chain_fields(); }
    std::vector<std::string> tallies() const override {
        return {"two levels", "with border texels", "with a cache miss"};
    }
    std::unique_ptr<texsim::rtl::StageRtl>
    open(texsim_model* model, int object, texsim_binding binding, int width, int height) override {
        texsim_address_constants c{};
        if (texsim_address_setup(model, object, binding, &c) != TEXSIM_OK) return nullptr;
        if (c.compressed)
            throw std::runtime_error("object " + std::to_string(object) + " binding " +
                                     std::to_string(int(binding)) +
                                     ": a block-compressed texture: the chain's read stage takes "
                                     "texel words and has no block decoder (docs/rtl.md)");
        texsim_filter_constants fc{};
        throw_on_error(texsim_filter_setup(model, object, binding, &fc));
        {
            auto image = std::make_shared<TexelImage>();
            std::uint32_t count = 0;
            throw_on_error(texsim_texture_words_count(model, object, binding, &count));
            image->words.resize(count);
            throw_on_error(
                texsim_texture_words(model, object, binding, 0, count, image->words.data()));
            std::int64_t v = 0;
            const auto knob = [&](const char* name) {
                throw_on_error(texsim_knob(model, name, &v));
                return v;
            };
            image->hardware.cache_size_kib = knob("cache.size_kib");
            image->hardware.cache_ways = knob("cache.ways");
            image->hardware.cache_line_bytes = knob("cache.line_bytes");
            image->hardware.cache_ports = knob("cache.ports");
            image->hardware.memory_latency = knob("memory.latency");
            image->hardware.memory_bytes_per_cycle = knob("memory.bytes_per_cycle");
            image->hardware.memory_max_outstanding = knob("memory.max_outstanding");
            image->hardware.timing_fragment_fifo = knob("timing.fragment_fifo");
            image_ = image;
            line_bytes_ = int(image->hardware.cache_line_bytes);
            // u, v, the levels and γ at every pixel from the model's perspective and LOD, and
            // the model's address there.
            auto pixels = std::make_shared<std::vector<ChainPixel>>();
            pixels->reserve(std::size_t(width) * std::size_t(height));
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x) {
                    const ModelFront front = model_front(model, object, binding, x, y);
                    ChainPixel px{};
                    px.lod = front.lod;
                    px.u_raw = front.persp.u_raw;
                    px.v_raw = front.persp.v_raw;
                    throw_on_error(texsim_address(model, object, binding, px.u_raw, px.v_raw,
                                                  &px.lod, &px.address));
                    pixels->push_back(px);
                }
            pixels_ = pixels;
        }
        width_ = width;
        std::unique_ptr<TexelMemory> memory;
        if (fixed_latency_ > 0)
            memory = std::make_unique<FixedLatencyMemory>(image_, fixed_latency_);
        else
            memory = std::make_unique<TimedTexelMemory>(image_, pixels_->size());
        auto rtl = std::make_unique<ChainRtl>(c, fc, pixels_, std::move(memory));
        rtl_ = rtl.get();
        return rtl;
    }
    unsigned expected(texsim_model* model, int object, texsim_binding binding, int x, int y,
                      std::int64_t* f) override {
        const std::size_t seq = std::size_t(y) * std::size_t(width_) + std::size_t(x);
        const ChainPixel& px = (*pixels_)[seq];
        const texsim_address_out& a = px.address;
        for (int k = 0; k < 4; ++k) {
            f[k] = a.fine.addr[k] / 4;
            f[4 + k] = a.coarse.addr[k] / 4;
        }
        f[8] = fetch_mask(a);
        texsim_filter_out want{};
        throw_on_error(texsim_filter(model, object, binding, &a, px.lod.gamma_raw, &want));
        for (int k = 0; k < 4; ++k) {
            f[kRequestFields + k] = want.rgba[k];
            f[kRequestFields + 4 + k] = want.unrounded_raw[k];
        }
        const bool miss = rtl_ && rtl_->memory().at(seq) && !rtl_->memory().all_hits(seq);
        return (a.two_levels ? 1u : 0u) |
               ((a.fine.border_mask | (a.two_levels ? a.coarse.border_mask : 0)) != 0 ? 2u : 0u) |
               (miss ? 4u : 0u);
    }
    // The lines the model's texels are in (TextureMemory::describe: the fine level's texels,
    // the coarse level's where two_levels, no border texel) and the filter's passes.
    void work(std::uint64_t seq, texsim::timing::PixelWork& w) const override {
        const texsim_address_out& a = (*pixels_)[std::size_t(seq)].address;
        std::array<std::uint32_t, 8> word{};
        for (std::size_t k = 0; k < 4; ++k) {
            word[k] = a.fine.addr[k] / 4;
            word[4 + k] = a.coarse.addr[k] / 4;
        }
        add_lines(word, fetch_mask(a), line_bytes_, w.lines);
        w.filter_passes = a.two_levels ? 2 : 1;
        w.level = a.fine.level;
    }

    // The timing model of a memory of latency 1: a cache that holds the whole image before the
    // pass, so that every lookup hits (its lines contiguous from 0: each set receives at most
    // its ways' lines when the cache has as many lines as the image).
    void warm(texsim::timing::TexelCache& cache) const override {
        if (fixed_latency_ != 1) return;
        const std::uint64_t lines =
            (std::uint64_t(image_->words.size()) * 4 + std::uint64_t(line_bytes_) - 1) /
            std::uint64_t(line_bytes_);
        const std::uint64_t room = std::uint64_t(cache.sets()) * std::uint64_t(cache.ways());
        if (lines > room)
            throw texsim::InputError(
                "--memory-latency",
                "the texture's image is " + std::to_string(lines) + " lines, the cache (" +
                    "cache.size_kib " + std::to_string(image_->hardware.cache_size_kib) +
                    ") holds " + std::to_string(room) +
                    ": the timing model's memory has a fixed latency only with a cache that "
                    "holds the whole image (rtl/configs/addr_filter_fixed.json)");
        for (std::uint64_t l = 0; l < lines; ++l) cache.warm(l);
    }
    // The timing model's memory has a fixed latency of 1 (a warm cache) and no other.
    bool cycles_compared() const override { return fixed_latency_ <= 1; }

private:
    // Bit k: texel k is read (not the border's; the coarse level only where two_levels).
    static unsigned fetch_mask(const texsim_address_out& a) {
        return (~unsigned(a.fine.border_mask) & 0xfu) |
               (a.two_levels ? (~unsigned(a.coarse.border_mask) & 0xfu) << 4 : 0u);
    }

    // The lookup last opened, the one the harness runs: its pixels, image, the frame's width,
    // and the chain the harness runs (whose memory says which pixels missed).
    std::shared_ptr<const std::vector<ChainPixel>> pixels_;
    std::shared_ptr<const TexelImage> image_;
    int width_ = 1;
    int line_bytes_ = 64;
    const ChainRtl* rtl_ = nullptr;
    int fixed_latency_ = 0;
};

} // namespace

// Its own option, then the harness's (cosim_harness.hpp):
//   --memory-latency N   serve the port at a fixed latency of N ≥ 1 cycles (FixedLatencyMemory)
//                        instead of the timing model's cache and memory
int main(int argc, char** argv) {
    int fixed_latency = 0;
    std::vector<char*> args;
    for (int i = 0; i < argc; ++i) {
        if (std::string(argv[i]) == "--memory-latency" && i + 1 < argc) {
            char* end = nullptr;
            const long v = std::strtol(argv[++i], &end, 10);
            if (*argv[i] == '\0' || *end != '\0' || v < 1 || v > 10000) {
                std::fprintf(stderr,
                             "addr_filter_cosim: --memory-latency: bad value '%s' (1 ... 10000 "
                             "cycles)\n",
                             argv[i]);
                return 2;
            }
            fixed_latency = int(v);
        } else {
            args.push_back(argv[i]);
        }
    }
    AddrFilterCosim stage(fixed_latency);
    return texsim::rtl::cosim_main(stage, int(args.size()), args.data());
}
