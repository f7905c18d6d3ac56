#include "bench/bench.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <thread>
#include <time.h>
#include <unistd.h>

#include "bench/oiio_lookups.hpp"
#include "cli/commands.hpp"
#include "image_io/image_io.hpp"
#include "testbench/testbench.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"
#include "texsim/simd.hpp"
#include "timing/frame_timing.hpp"

namespace texsim::bench {

namespace {

using Clock = std::chrono::steady_clock;

// The work of one frame for a measurement: returns the simulated cycles (timing model) or 0.
struct Work {
    std::string name;
    std::function<std::uint64_t()> frame;
    double lookups = 0; // per frame
    int threads = 1;
    std::vector<double> rates{}, wall_rates{}, cycle_rates{}, frame_rates{}; // per round
};

// Texture lookups of one frame as Pipeline::shade makes them (a lookup: one binding sampled at
// one pixel).
std::size_t count_lookups(const Pipeline& p) {
    std::size_t n = 0;
    const int w = p.scene().camera.width, h = p.scene().camera.height;
    for (int y = 0; y < h; ++y) {
        std::vector<PerspectiveNumerators> rows = p.start_row(0, y);
        for (int x = 0; x < w; ++x) {
            const PixelResult px = p.evaluate(x, y, rows);
            p.step_row(rows);
            // As Pipeline::shade looks them up: a contour's shape and outside only with the
            // contour effect on, and then not the plane's own texture.
            const bool contour = p.scene().effects.contour;
            if (px.contour)
                n += (contour ? 1 + (px.contour->outside_textured ? 1 : 0) : 0) +
                     (px.contour->inside_textured ? 1 : 0);
            else if (px.texture)
                n += 1;
        }
    }
    return n;
}

// How a measurement runs the functional model: the colour only (Pipeline::shade) or every
// stage's outputs (Pipeline::evaluate_span, what the sinks get).
enum class Path { Shade, Evaluate };

// Rows y ≡ first (mod step) of the frame; a checksum of the colours keeps the work from being
// optimised away.
std::uint64_t evaluate_rows(const Pipeline& p, Path path, int first, int step) {
    std::uint64_t sum = 0;
    const int w = p.scene().camera.width, h = p.scene().camera.height;
    std::vector<Rgba8> span(static_cast<std::size_t>(w));
    std::vector<PixelResult> results(path == Path::Evaluate ? std::size_t(w) : 0);
    for (int y = first; y < h; y += step) {
        if (path == Path::Shade) {
            // The span is written through a call the compiler cannot see into: two of its
            // pixels are checksum enough, and the harness stays out of the measurement.
            p.shade_span(0, y, w, span.data());
            sum += span.front()[0] + span.back()[3];
            continue;
        }
        // Every pixel's PixelResult, as the sinks get them (run_frame).
        p.evaluate_span(0, y, w, results.data());
        for (const PixelResult& px : results) sum += px.color[0] + px.color[3];
    }
    return sum;
}

std::atomic<std::uint64_t> g_sink{0}; // checksums land here

// The multi-thread row runs several frames per start of its threads, as a renderer keeps its
// pool: a frame of the fast path takes a few milliseconds, and starting and joining the threads
// (and the slower thread's last rows) for each one would be measured with it. About four
// million lookups per start.
int frames_per_launch(double lookups_per_frame) {
    return std::clamp(int(4e6 / std::max(1.0, lookups_per_frame)), 1, 32);
}

std::uint64_t evaluate_frame(const Pipeline& p, Path path, int threads, int frames = 1) {
    if (threads <= 1) {
        g_sink += evaluate_rows(p, path, 0, 1);
        return 0;
    }
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i)
        pool.emplace_back([&p, path, i, threads, frames] {
            for (int f = 0; f < frames; ++f) g_sink += evaluate_rows(p, path, i, threads);
        });
    for (std::thread& t : pool) t.join();
    return 0;
}

double cpu_seconds(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string mega(double r) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f M", r / 1e6);
    return b;
}

std::string times(double r) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2fx", r);
    return b;
}

std::string pad(std::string s, std::size_t n) {
    if (s.size() < n) s.append(n - s.size(), ' ');
    return s;
}

std::string lpad(std::string s, std::size_t n) {
    if (s.size() < n) s.insert(0, n - s.size(), ' ');
    return s;
}

} // namespace

int run_bench(const BenchOptions& o, std::ostream& out, std::ostream& progress) {
    Scene scene = load_scene(o.scene);
    cli::apply_resolution(scene, o.resolution);
    const int threads = o.threads > 0 ? o.threads : default_threads();
    const Pipeline functional(scene, PipelineOptions{false});
    const Pipeline golden(scene);
    progress << "bench: preparing the OpenImageIO textures and lookups\n";
    const OiioLookups oiio(functional);
    const double lookups = double(count_lookups(functional));
    if (lookups == 0) throw InputError(o.scene, "the frame makes no texture lookups");

    std::vector<Work> work;
    constexpr std::size_t kOiio = 6; // the reference row
    work.push_back({"functional, colour only (shade)",
                    [&] { return evaluate_frame(functional, Path::Shade, 1); }, lookups});
    work.push_back({"functional, all stage outputs",
                    [&] { return evaluate_frame(functional, Path::Evaluate, 1); }, lookups});
    work.push_back({"functional + golden comparison",
                    [&] { return evaluate_frame(golden, Path::Evaluate, 1); }, lookups});
    // What `texsim trace SCENE -o FILE` runs: the goldens' pipeline, the accuracy statistics
    // and the trace written to a file (in the temporary folder, removed afterwards).
    const std::string trace_path = (std::filesystem::temp_directory_path() /
                                    ("texsim-bench-" + std::to_string(::getpid()) + ".trace"))
                                       .string();
    struct RemoveAfter {
        const std::string& path;
        ~RemoveAfter() { std::remove(path.c_str()); }
    } remove_trace{trace_path};
    double trace_bytes = 0; // of one frame
    work.push_back({"stage trace to a file (texsim trace)",
                    [&] {
                        StatsSink stats(golden);
                        TraceSink trace(golden, trace_path);
                        run_frame(golden, {&stats, &trace}, nullptr, 1);
                        trace_bytes = double(std::filesystem::file_size(trace_path));
                        return std::uint64_t(0);
                    },
                    lookups});
    constexpr std::size_t kTrace = 3;
    work.push_back({"timing model (cycle-accurate)",
                    [&] { return timing::run_frame_timing(functional).stats.cycles; }, lookups});
    // The same frame's work described once, outside the measurement: the cycle loop's share.
    const timing::FrameWork frame_work(functional);
    work.push_back(
        {"timing model, cycle loop alone", [&] { return frame_work.run().cycles; }, lookups});
    work.push_back({"OpenImageIO TextureSystem trilinear",
                    [&] {
                        g_sink += std::uint64_t(oiio.run_once());
                        return std::uint64_t(0);
                    },
                    double(oiio.size())});
    if (threads > 1)
        work.push_back({"functional, colour only, " + std::to_string(threads) + " threads",
                        [&, frames = frames_per_launch(lookups)] {
                            return evaluate_frame(functional, Path::Shade, threads, frames);
                        },
                        lookups * frames_per_launch(lookups), threads});
    // The cost of each effect the scene uses: the same scene with it switched off.
    std::vector<std::unique_ptr<Pipeline>> without;
    const auto add_without = [&](const std::string& effect, bool Effects::*flag) {
        if (!(scene.effects.*flag)) return;
        Scene off = scene;
        off.effects.*flag = false;
        without.push_back(std::make_unique<Pipeline>(off, PipelineOptions{false}));
        const Pipeline& p = *without.back();
        work.push_back({"functional, colour only, " + effect + " off",
                        [&p] { return evaluate_frame(p, Path::Shade, 1); },
                        double(count_lookups(p))});
    };
    add_without("mipmap", &Effects::mipmap);
    const bool contour_used = std::any_of(scene.objects.begin(), scene.objects.end(),
                                          [](const Object& ob) { return bool(ob.contour); });
    if (contour_used) add_without("contour", &Effects::contour);

    // Rounds: each measurement in turn, repeated whole frames for its share of the round, so
    // the ratios come from neighbouring runs on a shared machine; medians over the rounds.
    // Rates are per second of CPU time (the thread's, or the process's for the multi-thread
    // row) — on a machine shared with other work, wall time mostly measures the others — and
    // per second of wall time, which the thread scaling is computed from.
    const double share = o.seconds / double(o.rounds) / double(work.size());
    for (int r = 0; r < o.rounds; ++r) {
        progress << "bench: round " << (r + 1) << "/" << o.rounds << "\n";
        for (Work& wk : work) {
            const clockid_t clock =
                wk.threads > 1 ? CLOCK_PROCESS_CPUTIME_ID : CLOCK_THREAD_CPUTIME_ID;
            const auto start = Clock::now();
            const double cpu_start = cpu_seconds(clock);
            double frames = 0, cycles = 0, elapsed = 0;
            do {
                cycles += double(wk.frame());
                frames += 1;
                elapsed = std::chrono::duration<double>(Clock::now() - start).count();
            } while (elapsed < share);
            const double cpu = cpu_seconds(clock) - cpu_start;
            wk.rates.push_back(frames * wk.lookups / cpu * double(wk.threads));
            wk.wall_rates.push_back(frames * wk.lookups / elapsed);
            wk.cycle_rates.push_back(cycles / cpu);
            wk.frame_rates.push_back(frames / cpu * double(wk.threads));
        }
    }

    const double oiio_rate = median(work[kOiio].rates);
    const double one_thread = median(work[0].rates);
    const double one_thread_wall = median(work[0].wall_rates);
    out << "texsim bench " << o.scene << ": " << scene.camera.width << "x" << scene.camera.height
        << ", " << std::size_t(lookups) << " texture lookups per frame, " << o.rounds
        << " rounds of " << work.size() << " measurements, medians; SIMD target " << simd_target()
        << " (of " << simd_target_list() << ")\n\n";
    out << pad("measurement", 40) << lpad("lookups/s", 12) << lpad("wall", 12)
        << lpad("vs OIIO", 10) << "  notes\n";
    for (const Work& wk : work) {
        const double per_thread = median(wk.rates) / double(wk.threads);
        std::string note;
        if (median(wk.cycle_rates) > 0) note = mega(median(wk.cycle_rates)) + " simulated cycles/s";
        if (wk.threads > 1)
            note = "wall-time scaling " + times(median(wk.wall_rates) / one_thread_wall) +
                   " over 1 thread";
        if (&wk == &work[kOiio]) note = "reference";
        if (&wk == &work[kTrace])
            note = mega(trace_bytes * median(wk.frame_rates)) + "B/s of trace (" +
                   mega(trace_bytes) + "B a frame)";
        if (wk.name.find(" off") != std::string::npos)
            note = "frame time " + times(median(work[0].frame_rates) / median(wk.frame_rates)) +
                   " of the full scene's";
        out << pad(wk.name, 40) << lpad(mega(per_thread), 12)
            << lpad(mega(median(wk.wall_rates)), 12) << lpad(times(per_thread / oiio_rate), 10)
            << "  " << note << "\n";
    }
    out << "\nlookups/s: per thread, per second of CPU time; wall: all threads, per second of wall "
           "time\n";
    out << "OpenImageIO " << image_io::module().library_version
        << " TextureSystem: " << mega(oiio_rate)
        << " lookups/s per thread; functional model (shade) " << times(one_thread / oiio_rate)
        << " of it per thread (SPEC §7 target 20x)\n";
    return 0;
}

} // namespace texsim::bench
