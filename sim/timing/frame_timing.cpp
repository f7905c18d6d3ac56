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

// Walks the Pipeline in raster order: a new row of accumulators at the start of every span
// (a tile's row, or a scanline), forward differences along it.
class RasterWalk {
public:
    RasterWalk(const Pipeline& p, RasterOrder order, int tile)
        : p_(p),
          order_(raster_order(p.scene().camera.width, p.scene().camera.height, order, tile)) {}
    bool next(PixelResult& out) {
        if (i_ >= order_.size()) return false;
        const auto [x, y] = order_[i_];
        if (i_ == 0 || order_[i_ - 1][1] != y || order_[i_ - 1][0] != x - 1)
            rows_ = p_.start_row(x, y);
        else
            p_.step_row(rows_);
        out = p_.evaluate(x, y, rows_);
        ++i_;
        return true;
    }

private:
    const Pipeline& p_;
    std::vector<std::array<int, 2>> order_;
    std::size_t i_ = 0;
    std::vector<PerspectiveNumerators> rows_;
};

} // namespace

FrameTiming run_frame_timing(const Pipeline& p, CycleObserver* observer,
                             const std::function<void(const Transaction&)>& retired) {
    const HardwareConfig& cfg = p.scene().hardware;
    const int w = p.scene().camera.width, h = p.scene().camera.height;
    const TextureMemory memory(p, Layout(cfg.timing_layout), int(cfg.cache_line_bytes));
    TimingModel model(cfg, p.has_contour());
    model.set_observer(observer);
    RasterWalk walk(p, RasterOrder(cfg.timing_raster), int(cfg.timing_tile_size));
    FrameTiming out;
    out.cycles.resize(std::size_t(w) * std::size_t(h));
    const auto source = [&](Transaction& x) {
        if (!walk.next(x.result)) return false;
        x.work = memory.describe(x.result);
        return true;
    };
    const auto sink = [&](Transaction&& x) {
        if (x.retire > UINT32_MAX) throw std::range_error("timing: more than 2^32 cycles");
        out.cycles[std::size_t(x.result.y) * std::size_t(w) + std::size_t(x.result.x)] = {
            std::uint32_t(x.issue), std::uint32_t(x.retire)};
        if (retired) retired(x);
    };
    out.stats = model.run(source, sink);
    return out;
}

} // namespace texsim::timing
