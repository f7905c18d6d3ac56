#include "timing/frame_timing.hpp"

#include <algorithm>
#include <stdexcept>

#include "timing/texture_memory.hpp"
#include "timing/timing_model.hpp"

namespace texsim::timing {

std::vector<std::array<int, 2>> raster_order(int w, int h, RasterOrder order, int tile) {
    std::vector<std::array<int, 2>> px;
    px.reserve(std::size_t(w) * std::size_t(h));
    if (order == RasterOrder::Scanline) tile = std::max(w, h);
    for (int ty = 0; ty < h; ty += tile)
        for (int tx = 0; tx < w; tx += tile)
            for (int y = ty; y < std::min(h, ty + tile); ++y)
                for (int x = tx; x < std::min(w, tx + tile); ++x) px.push_back({x, y});
    return px;
}

namespace {

// Walks the Pipeline in raster order (the order raster_order() lists, made span by span
// rather than stored: a frame's list would be 8 bytes a pixel), a span being a tile's row or a
// scanline: a new row of accumulators at the start of every span, forward differences along
// it.
class RasterWalk {
public:
    RasterWalk(const Pipeline& p, RasterOrder order, int tile)
        : p_(p), w_(p.scene().camera.width), h_(p.scene().camera.height),
          tile_(order == RasterOrder::Scanline ? std::max(w_, h_) : tile) {
        span_len_ = std::min(w_, tile_);
    }
    bool done() const { return tile_y_ >= h_; }
    // The next pixel (not done()) as evaluate() makes it: the whole span it starts is made at
    // once (Pipeline::evaluate_span, equal to evaluate() field for field). Valid until the
    // next call.
    const PixelResult& next() {
        if (k_ == 0) {
            span_.resize(std::size_t(span_len_));
            p_.evaluate_span(span_x_, y_, span_len_, span_.data());
        }
        const PixelResult& px = span_[std::size_t(k_)];
        step();
        return px;
    }
    // The next pixel's lookups through the fast path, for a scene without free forms: the
    // lookups of the whole span it starts are made at once (Pipeline::lookups_span). Valid
    // until the next call.
    const PixelLookups& next_lookups(int& x, int& y) {
        if (k_ == 0) {
            lookups_.resize(std::size_t(span_len_));
            p_.lookups_span(span_x_, y_, span_len_, lookups_.data(),
                            FastSampler::Outputs::Footprints);
        }
        x = span_x_ + k_;
        y = y_;
        const PixelLookups& l = lookups_[std::size_t(k_)];
        step();
        return l;
    }

private:
    // Tiles row-major, rows inside a tile, pixels inside a row (edge tiles clipped).
    void step() {
        if (++k_ < span_len_) return;
        k_ = 0;
        if (++y_ < std::min(h_, tile_y_ + tile_)) return;
        tile_x_ += tile_;
        if (tile_x_ >= w_) {
            tile_x_ = 0;
            tile_y_ += tile_;
        }
        y_ = tile_y_;
        span_x_ = tile_x_;
        span_len_ = std::min(w_, tile_x_ + tile_) - tile_x_;
    }

    const Pipeline& p_;
    int w_, h_, tile_;
    int tile_x_ = 0, tile_y_ = 0, y_ = 0, span_x_ = 0, span_len_ = 0, k_ = 0;
    std::vector<PixelResult> span_;     // next: the current span's pixels
    std::vector<PixelLookups> lookups_; // next_lookups: the current span's lookups
};

// The free-form part of a pipeline the TimingModel is built for: whether free-form pixels
// come, and the longest Phong latency of a lit object (its registers after the filter).
struct FreeformLimits {
    bool present = false;
    int max_phong = 0;
};
FreeformLimits freeform_limits(const Pipeline& p) {
    FreeformLimits l;
    if (!p.freeform()) return l;
    l.present = true;
    const Scene& scene = p.scene();
    const StageTiming t = stage_timing(scene.hardware);
    const int lights = int(scene.volume.lights.size());
    if (lights > 0)
        for (const Object& o : scene.objects)
            if (o.shading.material)
                l.max_phong =
                    std::max(l.max_phong, t.phong_latency(o.shading.material->shininess, lights));
    return l;
}

} // namespace

FrameTiming run_frame_timing(const Pipeline& p, CycleObserver* observer,
                             const std::function<void(const Transaction&)>& retired) {
    const HardwareConfig& cfg = p.scene().hardware;
    const int w = p.scene().camera.width, h = p.scene().camera.height;
    const TextureMemory memory(p, int(cfg.cache_line_bytes));
    const FreeformLimits ff = freeform_limits(p);
    TimingModel model(cfg, p.has_contour(), ff.present, ff.max_phong);
    model.set_observer(observer);
    RasterWalk walk(p, RasterOrder(cfg.timing_raster), int(cfg.timing_tile_size));
    FrameTiming out;
    out.cycles.resize(std::size_t(w) * std::size_t(h));
    const auto record = [&](const TimedPixel& x) {
        if (x.retire > UINT32_MAX) throw std::range_error("timing: more than 2^32 cycles");
        out.cycles[std::size_t(x.y) * std::size_t(w) + std::size_t(x.x)] = {
            std::uint32_t(x.issue), std::uint32_t(x.retire)};
    };
    if (!retired && !p.freeform()) {
        // Only the work is needed: the fast path's lookups and footprints describe it.
        const auto source = [&](TimedPixel& x) {
            if (walk.done()) return false;
            memory.describe(walk.next_lookups(x.x, x.y), x.work);
            return true;
        };
        out.stats = model.run(source, record);
        return out;
    }
    if (!retired) {
        // The PixelResult is needed only to describe the pixel's work.
        const auto source = [&](TimedPixel& x) {
            if (walk.done()) return false;
            const PixelResult& px = walk.next();
            x.x = px.x;
            x.y = px.y;
            memory.describe(px, x.work);
            return true;
        };
        out.stats = model.run(source, record);
        return out;
    }
    // The PixelResults of the pixels in flight (and the one about to issue), by sequence
    // number: the source evaluates pixel n into slot n, its retirement hands it on.
    std::size_t slots = 1;
    while (slots < model.max_in_flight() + 1) slots *= 2;
    std::vector<PixelResult> results(slots);
    std::uint64_t produced = 0;
    const auto source = [&](TimedPixel& x) {
        if (walk.done()) return false;
        PixelResult& px = results[std::size_t(produced) & (slots - 1)];
        px = walk.next();
        ++produced;
        x.x = px.x;
        x.y = px.y;
        memory.describe(px, x.work);
        return true;
    };
    Transaction t;
    const auto sink = [&](const TimedPixel& x) {
        record(x);
        t.result = std::move(results[std::size_t(x.seq) & (slots - 1)]);
        t.work = x.work;
        t.seq = x.seq;
        t.issue = x.issue;
        t.retire = x.retire;
        t.all_hits = x.all_hits;
        retired(t);
    };
    out.stats = model.run(source, sink);
    return out;
}

FrameWork::FrameWork(const Pipeline& p)
    : cfg_(p.scene().hardware), contour_stage_(p.has_contour()) {
    const FreeformLimits ff = freeform_limits(p);
    freeform_ = ff.present;
    max_phong_ = ff.max_phong;
    const TextureMemory memory(p, int(cfg_.cache_line_bytes));
    RasterWalk walk(p, RasterOrder(cfg_.timing_raster), int(cfg_.timing_tile_size));
    PixelWork w;
    first_line_.push_back(0);
    while (!walk.done()) {
        const PixelResult& px = walk.next();
        memory.describe(px, w);
        xy_.push_back({px.x, px.y});
        passes_level_.push_back({w.filter_passes, w.level});
        if (freeform_) freeform_work_.push_back(w.freeform);
        lines_.insert(lines_.end(), w.lines.begin(), w.lines.end());
        if (lines_.size() > UINT32_MAX) throw std::range_error("timing: frame too large");
        first_line_.push_back(std::uint32_t(lines_.size()));
    }
}

TimingStats FrameWork::run(const std::function<void(const TimedPixel&)>& retired,
                           bool skip_idle) const {
    TimingModel model(cfg_, contour_stage_, freeform_, max_phong_);
    model.set_skip_idle(skip_idle);
    std::size_t k = 0;
    const auto source = [&](TimedPixel& x) {
        if (k == xy_.size()) return false;
        x.x = xy_[k][0];
        x.y = xy_[k][1];
        x.work.filter_passes = passes_level_[k][0];
        x.work.level = passes_level_[k][1];
        if (freeform_) x.work.freeform = freeform_work_[k];
        for (std::uint32_t l = first_line_[k]; l < first_line_[k + 1]; ++l)
            x.work.lines.push_back(lines_[l]);
        ++k;
        return true;
    };
    return model.run(source, retired);
}

} // namespace texsim::timing
