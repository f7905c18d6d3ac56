// What the timing model moves through its stages: one screen pixel. The model sees only what
// the pixel asks of the hardware (PixelWork: its cache lines and filter passes), never its
// values: a TimedPixel in flight is x, y, the PixelWork and the timing fields. The functional
// values (the PixelResult) stay with the caller; run_frame_timing hands them back, unchanged,
// with each retired pixel's cycles as a Transaction.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>

#include "timing/stage_timing.hpp"
#include "unit/pipeline.hpp"

namespace texsim::timing {

// The distinct cache lines of one pixel, in the order they are first touched. Fixed capacity:
// a pixel makes at most 4 texture lookups (a contour plane: its texture, the shape and the
// inside and outside layers, TextureMemory::describe; a free form: 1), each of at most 2
// levels of 4 texels, so at most 4 · 2 · 4 = 32 distinct lines. push_back beyond that throws.
class LineList {
public:
    static constexpr int kCapacity = 32;

    int size() const { return size_; }
    bool empty() const { return size_ == 0; }
    std::uint64_t operator[](int k) const { return lines_[std::size_t(k)]; }
    const std::uint64_t* begin() const { return lines_.data(); }
    const std::uint64_t* end() const { return lines_.data() + size_; }
    void clear() { size_ = 0; }
    void push_back(std::uint64_t line) {
        if (size_ == kCapacity)
            throw std::length_error("timing: a pixel touches more than 32 cache lines");
        lines_[std::size_t(size_++)] = line;
    }
    // Adds `line` unless it is already in the list.
    void add_distinct(std::uint64_t line) {
        for (int k = 0; k < size_; ++k)
            if (lines_[std::size_t(k)] == line) return;
        push_back(line);
    }

private:
    std::array<std::uint64_t, kCapacity> lines_{};
    int size_ = 0;
};

// What one pixel asks of the clocked stages.
struct PixelWork {
    LineList lines;        // distinct cache-line numbers (byte address / line size)
    int filter_passes = 0; // bilinear passes: 1 per level per texture lookup
    int level = 0;         // fine level of the first lookup (for waveforms)
    FreeformWork freeform; // a free form's mapping, curved-surface LOD, 3D lookups, Phong

    void clear() {
        lines.clear();
        filter_passes = 0;
        level = 0;
        freeform = {};
    }
};

// A pixel in the timing model. A source fills x, y and work; the model sets the rest.
struct TimedPixel {
    int x = -1, y = -1; // screen pixel (for the sink and the waveforms)
    PixelWork work;
    std::uint64_t seq = 0;    // order of issue, from 0
    std::uint64_t issue = 0;  // cycle the raster pushed it into the unit
    std::uint64_t retire = 0; // cycle it left the last stage
    bool all_hits = true;     // every line hit in the tag check (in-flight lines count as hits)
    int lines_ii = 1;  // cycles of the tag check and the data read: max(1, ⌈lines/ports⌉)
    int filter_ii = 1; // the filter's II: max(1, ⌈passes/units⌉, Phong's lights)
    // Set at issue from work (StageTiming::charges): the perspective stage's II and latency
    // (the mapping unit's for a free form), the LOD's latency, Phong's latency after the filter.
    int front_ii = 1, front_latency = 1, lod_latency = 1, filter_extra_latency = 0;
};

// A retired pixel with its functional values, for callers of run_frame_timing that want them.
struct Transaction {
    PixelResult result;
    PixelWork work;
    std::uint64_t seq = 0;
    std::uint64_t issue = 0;
    std::uint64_t retire = 0;
    bool all_hits = true;
};

} // namespace texsim::timing
