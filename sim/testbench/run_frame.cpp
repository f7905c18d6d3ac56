#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <mutex>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <unistd.h>

#include "testbench/testbench.hpp"
#include "texsim/error.hpp"

namespace texsim {

namespace {

// Progress on one line, updated in place, once the frame takes longer than a second.
class Progress {
public:
    Progress(std::ostream* out, int rows) : out_(out), rows_(rows) {}
    void row_done(int y) {
        if (!out_) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - start_ > std::chrono::seconds(1) &&
            now - last_ > std::chrono::milliseconds(250)) {
            *out_ << "\rrendering: row " << (y + 1) << "/" << rows_ << " ("
                  << (100 * (y + 1) / rows_) << "%)" << std::flush;
            last_ = now;
            shown_ = true;
        }
    }
    void done() {
        if (shown_)
            *out_ << "\rrendering: row " << rows_ << "/" << rows_ << " (100%)\n" << std::flush;
    }

private:
    std::ostream* out_;
    int rows_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
    bool shown_ = false;
};

void evaluate_row(const Pipeline& p, int y, int w, std::vector<PixelResult>& out) {
    out.resize(std::size_t(w));
    p.evaluate_span(0, y, w, out.data());
}

void feed_row(const std::vector<FrameSink*>& sinks, const std::vector<PixelResult>& row, int y) {
    for (const PixelResult& px : row)
        for (FrameSink* s : sinks) s->pixel(px);
    for (FrameSink* s : sinks) s->end_row(y);
}

// Workers evaluate whole scanlines (each started with start_row, so a row's bits do not depend
// on who computes it) into a ring of row buffers; the calling thread hands the rows to the
// sinks strictly in scanline order. Memory: 2·threads rows of PixelResult, whatever the height.
void run_rows_threaded(const Pipeline& p, const std::vector<FrameSink*>& sinks, int threads,
                       Progress& progress, int first, int h) {
    const int w = p.scene().camera.width;
    const int slots = 2 * threads;
    std::vector<std::vector<PixelResult>> ring(static_cast<std::size_t>(slots));
    std::vector<int> ready(static_cast<std::size_t>(slots), -1); // row held by each slot, −1 = none
    std::mutex m;
    std::condition_variable cv;
    int next_row = first, consumed = first; // rows < consumed are handed on; their slots are free
    bool stop = false;
    std::exception_ptr error;

    const auto worker = [&] {
        try {
            for (;;) {
                int y;
                {
                    std::unique_lock lock(m);
                    // Row y uses slot y % slots, free once row y − slots was consumed.
                    cv.wait(lock,
                            [&] { return stop || next_row >= h || next_row < consumed + slots; });
                    if (stop || next_row >= h) return;
                    y = next_row++;
                }
                evaluate_row(p, y, w, ring[std::size_t(y % slots)]);
                {
                    std::lock_guard lock(m);
                    ready[std::size_t(y % slots)] = y;
                }
                cv.notify_all();
            }
        } catch (...) {
            std::lock_guard lock(m);
            if (!error) error = std::current_exception();
            stop = true;
            cv.notify_all();
        }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
    try {
        for (int y = first; y < h; ++y) {
            const std::size_t slot = std::size_t(y % slots);
            {
                std::unique_lock lock(m);
                cv.wait(lock, [&] { return stop || ready[slot] == y; });
                if (stop) break;
            }
            feed_row(sinks, ring[slot], y);
            progress.row_done(y);
            {
                std::lock_guard lock(m);
                ready[slot] = -1;
                consumed = y + 1;
            }
            cv.notify_all();
        }
    } catch (...) {
        std::lock_guard lock(m);
        if (!error) error = std::current_exception();
        stop = true;
    }
    cv.notify_all();
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
}

} // namespace

int default_threads() {
    const unsigned n = std::thread::hardware_concurrency();
    return n == 0 ? 1 : int(std::min(n, 256u));
}

void run_frame(const Pipeline& p, const std::vector<FrameSink*>& sinks, std::ostream* progress,
               int threads, RowBand rows) {
    const int w = p.scene().camera.width, frame_h = p.scene().camera.height;
    const int first = rows.first, h = rows.end < 0 ? frame_h : rows.end;
    if (first < 0 || first > h || h > frame_h)
        throw std::logic_error("run_frame: rows " + std::to_string(first) + ":" +
                               std::to_string(h) + " outside the frame");
    Progress shown(progress, frame_h);
    if (threads <= 1) {
        std::vector<PixelResult> row;
        for (int y = first; y < h; ++y) {
            evaluate_row(p, y, w, row);
            feed_row(sinks, row, y);
            shown.row_done(y);
        }
    } else {
        run_rows_threaded(p, sinks, threads, shown, first, h);
    }
    shown.done();
    // Two phases: a sink that fails to seal (the trace's last write on /dev/full, say) throws
    // before anything is published, and every temporary is removed by its owner.
    for (FrameSink* s : sinks) s->seal();
    // Copies into devices first: /dev/full fails there, before any file is renamed into place.
    for (FrameSink* s : sinks)
        if (s->publishes_by_copy()) s->publish();
    for (FrameSink* s : sinks)
        if (!s->publishes_by_copy()) s->publish();
}

} // namespace texsim
