// The testbench (SPEC §6): walks the screen's pixels in scanline order, runs the pipeline
// (fixed and golden), and hands each PixelResult to its sinks: error statistics, the EXR
// writer, the stage-trace writer.
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "testbench/error_stats.hpp"
#include "testbench/pending_file.hpp"
#include "testbench/volume_trace.hpp"
#include "texsim/trace.hpp"
#include "unit/pipeline.hpp"

namespace texsim {

class FrameSink {
public:
    virtual ~FrameSink() = default;
    virtual void pixel(const PixelResult& px) = 0;
    virtual void end_row(int /*y*/) {}
    // The frame is complete: finish the output into its temporary (may fail, InputError).
    virtual void seal() {}
    // Every sink is sealed: move the output into place.
    virtual void publish() {}
    // The output is copied into a device or a pipe when published (pending_file.hpp): the
    // publish that can fail on a full device, so run_frame does these before any rename.
    virtual bool publishes_by_copy() const { return false; }
};

// An output finished before the frame (the timing model's VCD and statistics) that is
// published together with the frame's outputs.
class PendingFileSink : public FrameSink {
public:
    explicit PendingFileSink(PendingFile& f) : file_(f) {}
    void pixel(const PixelResult&) override {}
    void publish() override { file_.publish(); }
    bool publishes_by_copy() const override { return file_.publishes_by_copy(); }

private:
    PendingFile& file_;
};

// Renders the frame through every sink, then seals every sink and, only when all are sealed,
// publishes them (two phases: an output that fails leaves none behind); progress (a line on
// stderr-like `progress`, updated in place) when the frame takes longer than a second. With
// threads > 1, that many workers evaluate whole scanlines (each from its own start_row) while
// the calling thread feeds the sinks row by row in scanline order, so every sink sees exactly
// the 1-thread sequence: trace and statistics are byte-identical for any thread count, the
// EXR's pixels too. Memory: 2·threads rows.
// With `rows`, only scanlines rows.first … rows.end − 1 go through the sinks (a row band,
// `texsim trace --rows`); each row's bits are the same as in the whole frame.
struct RowBand {
    int first = 0, end = -1; // end −1: the frame's height
};
void run_frame(const Pipeline& p, const std::vector<FrameSink*>& sinks, std::ostream* progress,
               int threads = 1, RowBand rows = {});
// The default of --threads: std::thread::hardware_concurrency(), 1 when it is unknown.
int default_threads();

class StatsSink : public FrameSink {
public:
    explicit StatsSink(const Pipeline& p) : stats(p) {}
    void pixel(const PixelResult& px) override { stats.add(px); }
    ErrorStats stats;
};

// Streams scanlines to an EXR through OpenImageIO: RGBA (half) and one float channel per
// stage value and per stage error. Writes to a temporary file closed by seal() and renamed by
// publish(); the destructor removes it if the frame was not published.
class ExrSink : public FrameSink {
public:
    ExrSink(const Pipeline& p, const std::string& path); // InputError if it cannot be written
    ~ExrSink() override;
    void pixel(const PixelResult& px) override;
    void end_row(int y) override;
    void seal() override;
    void publish() override;
    bool publishes_by_copy() const override;
    static std::vector<std::string> channel_names(const Pipeline& p);
    // The header's DateTime: SOURCE_DATE_EPOCH as "YYYY:MM:DD HH:MM:SS" (UTC), or empty when it
    // is not set, so that the same command writes the same bytes; InputError on a bad value.
    static std::string date_time();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Per pixel of a frame (index y·width + x), from the timing model (sim/timing): the cycle the
// pixel entered the unit and the cycle it left.
struct PixelCycles {
    std::uint32_t issue = 0, retire = 0;
};

// Writes the stage trace: one record per pixel per stage present at that pixel. With
// `timing` (one entry per pixel of the frame), every pixel also gets a `timing` record
// (issue, retire: u32.0 cycles). With a `piece` other than the whole trace, a row band's part
// of it (`texsim trace --rows`): the header only in the first band, the trailer only in the
// last, which counts the earlier bands' records (count() of each earlier pixel, handed to
// add_earlier_records).
class TraceSink : public FrameSink {
public:
    TraceSink(const Pipeline& p, const std::string& path,
              const std::vector<PixelCycles>* timing = nullptr,
              trace::Writer::Piece piece = trace::Writer::Piece{});
    void pixel(const PixelResult& px) override;
    // The number of records pixel() writes for px, without writing them.
    std::uint64_t count(const PixelResult& px);
    void add_earlier_records(std::uint64_t n) { writer_.add_earlier_records(n); }
    void seal() override { writer_.seal(); }
    void publish() override {
        writer_.publish();
        file_.publish();
    }
    static trace::Header make_header(const Pipeline& p, bool with_timing = false);

private:
    template <class Out> // trace::Writer, or RecordCounter for count()
    void records(const PixelResult& px, Out& out);

    trace::Header header_;
    PendingFile file_; // streamed in place to a pipe or a device (pending_file.hpp)
    trace::Writer writer_;
    const std::vector<PixelCycles>* timing_;
    std::vector<std::uint64_t> bits_;
    std::size_t stage_ids_[32]{};                   // by slot (trace_sink.cpp), at least kSlotCount
    std::optional<VolumeTraceWriter> volume_trace_; // the volume path's records (volume_trace.hpp)
};

} // namespace texsim
