// The volume path's part of the testbench's sinks (docs/trace_format.md, docs/stage_volume.md):
// trace stages and records, EXR channels, error statistics. The sinks (trace_sink.cpp,
// exr_sink.cpp, error_stats.cpp) call these where a pixel carries a VolumePixel.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "testbench/error_stats.hpp"
#include "texsim/trace.hpp"
#include "unit/volume_path.hpp"

namespace texsim {

// Stages (only those the scene uses):
//   vol.l0 … vol.l{N−1}  the lookups of a pixel in evaluation order (N = max_lookups()):
//                        u, v, w (s4.24, after the chain's offsets), mflags (the mapping's
//                        pole/seam/origin flags), i0u, i0v, i0w, wu, wv, ww (u0.8), r, g, b, t
//   vol.chars            the characteristics: r, g, b, t, ambient, diffuse, specular, lit
//   vol.march            entry u, v, w, exit u, v, w (s4.24), steps, samples, r, g, b, a
void declare_volume_stages(const VolumePath& v, trace::Header& h);

// Stands in for a trace::Writer where records are counted, not written (the rows before a row
// band, whose records the band's trailer counts: TraceSink::count).
struct RecordCounter {
    std::uint64_t records = 0;
    void write(int, int, std::size_t, std::span<const std::uint64_t>) { ++records; }
};

class VolumeTraceWriter {
public:
    explicit VolumeTraceWriter(const trace::Header& h); // after declare_volume_stages
    // Out: trace::Writer or RecordCounter.
    template <class Out>
    void write(Out& w, int x, int y, const VolumePixel& v);

private:
    std::vector<std::size_t> lookup_ids_;
    std::size_t chars_id_, march_id_, none_;
    std::vector<std::uint64_t> bits_;
};

struct VolumeExrChannel {
    std::string name;
    std::function<float(const VolumePixel&)> value; // 0 where a pixel has no VolumePixel
};
// tex3d.u, tex3d.v, tex3d.w (the first lookup's coordinates after the chain's offsets; a
// march: its entry), tex3d.lookups, march.steps, march.samples, err.tex3d (max stage-local
// lookup error, 8-bit LSB), e2e.tex3d, err.march.
std::vector<VolumeExrChannel> volume_exr_channels(const VolumePath& v);

// Statistics (8-bit LSB): "volume local" (≤ 1, SPEC §4.4's stage-local target), "volume e2e",
// "march local" (≤ 1: compositing of the same classified samples), "march e2e".
std::vector<ErrorStat> volume_error_stats();
// Adds the pixel's errors to stats[first …first + 3] (in volume_error_stats() order).
void add_volume_errors(std::vector<ErrorStat>& stats, std::size_t first, const VolumePixel& v,
                       const PixelResult& px);
double max_channel_error(const Rgba8& c, const std::array<double, 4>& golden);

} // namespace texsim
