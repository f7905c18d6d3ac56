// The clocked timing model on hand-made transactions: every expected cycle count is derived by
// hand in the comment above it from the stage formulas of sim/timing/stage_timing.hpp and the
// handshake rules of pipe_stage.hpp / timed_fifo.hpp (docs/timing.md).
//
// Default knobs: mul_latency 3, newton_steps 2, log2_interpolate 1, address_latency 2,
// filter_latency 4, fifo_depth 4, cache.ports 4, memory.latency 200, line 64 B, 16 B/cycle.
//   perspective L = 2 + (2·2 + 1)·3 = 17      lod L = 3 + 3 = 6      address L = 2
//   tag L = 1 (≤ 4 lines)   read L = 1   filter L = 4 + II − 1 (II = ⌈passes/units⌉)
// A pixel issued at cycle k is accepted by perspective at k + 1 and each stage's successor
// accepts it L cycles after it; it retires in the last stage's cycle t + L − 1, so with no
// stall its latency is ΣL and N pixels one per cycle take N + ΣL cycles (cycles 0 … N−1+ΣL).
// Bilinear: ΣL = 17 + 6 + 2 + 1 + 1 + 4 = 31.
#include <doctest/doctest.h>

#include <vector>

#include <nlohmann/json.hpp>

#include "timing/memory_model.hpp"
#include "timing/texel_cache.hpp"
#include "timing/timing_model.hpp"

using namespace texsim;
using namespace texsim::timing;

namespace {

constexpr std::uint64_t kBilinearLatency = 31;

// N pixels, each touching the cache lines `lines` with `passes` filter passes.
TimingStats run_pixels(const HardwareConfig& cfg, int n, std::vector<std::uint64_t> lines,
                       int passes, bool warm, std::vector<TimedPixel>* retired = nullptr,
                       bool skip_idle = true) {
    TimingModel m(cfg, false);
    m.set_skip_idle(skip_idle);
    if (warm)
        for (std::uint64_t l : lines) m.cache().warm(l);
    int issued = 0;
    const auto source = [&](TimedPixel& x) {
        if (issued == n) return false;
        x.x = issued++;
        x.y = 0;
        for (std::uint64_t l : lines) x.work.lines.push_back(l);
        x.work.filter_passes = passes;
        return true;
    };
    const auto sink = [&](const TimedPixel& x) {
        if (retired) retired->push_back(x);
    };
    return m.run(source, sink);
}

} // namespace

TEST_CASE("timing: stage latencies follow the configuration") {
    const HardwareConfig cfg;
    const StageTiming t = stage_timing(cfg);
    CHECK(t.perspective == 17); // 2 + (2·newton_steps + 1)·mul_latency
    CHECK(t.lod == 6);          // 3 + mul_latency (log2 interpolation on)
    CHECK(t.address == 2);
    CHECK(t.line_transfer == 4); // ⌈64 / 16⌉
    CHECK(t.filter_interval(2) == 2);
    CHECK(t.filter_latency(2) == 5);
    HardwareConfig c3 = cfg;
    c3.persp_newton_steps = 3;
    c3.timing_mul_latency = 4;
    CHECK(stage_timing(c3).perspective == 2 + 7 * 4);
}

TEST_CASE("timing: N bilinear pixels, all hits, one unit: N + 31 cycles, every latency 31") {
    const HardwareConfig cfg;
    for (int n : {1, 2, 50}) {
        std::vector<TimedPixel> out;
        const TimingStats s = run_pixels(cfg, n, {7}, 1, true, &out);
        CHECK(s.cycles == std::uint64_t(n) + kBilinearLatency);
        CHECK(s.cache_misses == 0);
        CHECK(s.latency.max() == kBilinearLatency);
        CHECK(s.latency.percentile(0.5) == kBilinearLatency);
        REQUIRE(out.size() == std::size_t(n));
        for (int k = 0; k < n; ++k) {
            CHECK(out[std::size_t(k)].x == k); // in order
            CHECK(out[std::size_t(k)].issue == std::uint64_t(k));
        }
        // Each stage busy / stall / starve covers every cycle.
        for (const StageStats& st : s.stages) CHECK(st.busy + st.stall + st.starve == s.cycles);
    }
}

TEST_CASE(
    "timing: trilinear with one bilinear unit takes twice the filter cycles, two units none") {
    // One unit: the filter's II is 2 and its latency 4 + 1 = 5. It takes pixel 0 at
    // b = 1 + 17 + 6 + 2 + 1 + 1 = 28 and pixel k at 28 + 2k (its input never runs dry: the
    // stages upstream deliver one per cycle), so the last retires at 28 + 2(N−1) + 5 − 1:
    // cycles = 2N + 31 = (N + 31) + N.
    HardwareConfig cfg;
    const int n = 50;
    const TimingStats bi = run_pixels(cfg, n, {7}, 1, true);
    const TimingStats tri = run_pixels(cfg, n, {7}, 2, true);
    CHECK(bi.cycles == 81);
    CHECK(tri.cycles == 2 * n + 31);
    CHECK(tri.cycles - bi.cycles == std::uint64_t(n));
    CHECK(bi.stage("filter")->issue_cycles == std::uint64_t(n));
    CHECK(tri.stage("filter")->issue_cycles == std::uint64_t(2 * n));
    // Two units: II 1, latency 4: the same as bilinear.
    cfg.timing_bilinear_units = 2;
    const TimingStats tri2 = run_pixels(cfg, n, {7}, 2, true);
    CHECK(tri2.cycles == bi.cycles);
    CHECK(tri2.stage("filter")->issue_cycles == std::uint64_t(n));
}

TEST_CASE("timing: one miss with nothing to hide it adds memory.latency + the line transfer") {
    // Cold cache, every pixel reads line 7: pixel 0 misses at its tag check (cycle t), the
    // request leaves at t + 1, the line's first byte comes 200 cycles later and the 64-byte
    // line takes ⌈64/16⌉ = 4 cycles: usable at t + 1 + 204, where a hit is usable at t + 1.
    // All later pixels hit (on the line in flight) and wait behind pixel 0 in order; once it
    // goes, the read stage takes one per cycle (its fragment FIFO never runs dry), so
    // cycles = N + 31 + 204 = 285 for N = 50, with a fragment FIFO of 64 (all 50 fit) or of 8
    // (the stages upstream stall, then resume at one per cycle).
    HardwareConfig cfg;
    for (int fifo : {64, 8}) {
        cfg.timing_fragment_fifo = fifo;
        const TimingStats s = run_pixels(cfg, 50, {7}, 1, false);
        CHECK(s.cycles == 50 + kBilinearLatency + 204);
        CHECK(s.cache_misses == 1);
        CHECK(s.cache_hits == 49);
        CHECK(s.bytes_read == 64);
        CHECK(s.latency.max() == kBilinearLatency + 204); // pixel 0
    }
    // Memory latency 0 still pays the transfer: + 4.
    cfg.memory_latency = 0;
    CHECK(run_pixels(cfg, 50, {7}, 1, false).cycles == 50 + kBilinearLatency + 4);
}

TEST_CASE("timing: a full FIFO stalls the stage upstream for exactly the cycles it is full") {
    // Trilinear, one unit, all hits, fifo_depth D = 4, N = 20. The read stage (latency 1)
    // pushes pixel k into the read→filter FIFO at a + k while it has room; the filter pops
    // pixel j at a + 1 + 2j. Flags are registered: a push at cycle t needs fewer than D
    // entries at the start of t. At the start of a + k the FIFO holds k − ⌊k/2⌋ = ⌈k/2⌉, so
    // pixels 0 … 2D − 2 go at a + k and pixel k ≥ 2D − 1 waits for the pop of pixel k − D
    // (at a + 1 + 2(k − D)): it goes at a + 2 + 2(k − D), one cycle after it was ready. So
    // the read stage stalls N − (2D − 1) = 13 cycles, each one a cycle the FIFO is full; the
    // FIFO is full once more, the cycle after the last push, with nothing waiting: 14.
    HardwareConfig cfg;
    const int n = 20, d = 4;
    const TimingStats s = run_pixels(cfg, n, {7}, 2, true);
    CHECK(s.stage("read")->stall == std::uint64_t(n - (2 * d - 1)));
    CHECK(s.fifo("read->filter")->full_cycles == std::uint64_t(n - 2 * d + 2));
    CHECK(s.stage("filter")->stall == 0);
}

TEST_CASE("timing: fragment FIFO of one entry: no latency hiding, half rate at best") {
    // A depth-1 FIFO with registered flags passes one entry every two cycles.
    HardwareConfig cfg;
    cfg.timing_fragment_fifo = 1;
    const TimingStats s = run_pixels(cfg, 50, {7}, 1, true);
    // The read stage takes pixel k at 28 + 2k (tag pushes at 27 + 2k), retires at 28 + 2k + 3.
    CHECK(s.cycles == 28 + 2 * 49 + 3 + 1);
}

TEST_CASE("timing: texel cache: LRU eviction order on a hand-made sequence") {
    // 2 ways × 2 sets of 64-byte lines (256 bytes); line n goes to set n mod 2.
    TexelCache c(256, 2, 64);
    REQUIRE(c.sets() == 2);
    // Set 0, contents listed least recently used first:
    //   0 miss {0}; 2 miss {0,2}; 0 hit {2,0}; 4 miss, evicts 2 {0,4}; 2 miss, evicts 0
    //   {4,2}; 4 hit {2,4}; 0 miss, evicts 2 {4,0}; 4 hit {0,4}; 2 miss, evicts 0 {4,2}.
    // Set 1: 1 miss {1}; 1 hit {1}; 3 miss {1,3}.  → 4 hits, 8 misses.
    struct Step {
        std::uint64_t line;
        bool hit;
    };
    const Step seq[] = {{0, false}, {2, false}, {0, true},  {4, false}, {2, false}, {4, true},
                        {0, false}, {4, true},  {2, false}, {1, false}, {1, true},  {3, false}};
    int hits = 0;
    for (const Step& s : seq) {
        INFO("line " << s.line);
        CHECK(c.access(s.line, 0).hit == s.hit);
        hits += s.hit;
    }
    CHECK(hits == 4);
    CHECK(c.hits() == std::uint64_t(hits));
    CHECK(c.misses() == std::size(seq) - std::uint64_t(hits));
    CHECK_THROWS(TexelCache(64, 2, 64)); // one line, two ways
}

TEST_CASE("timing: memory: the return bus serialises lines - outstanding misses are bounded") {
    // latency 10, transfer 4: requests at cycles 0 and 0 arrive at 0 + 1 + 10 + 4 = 15 and 19.
    MemoryModel m(10, 4, 2, 64);
    CHECK(m.request(0) == 15);
    CHECK(m.request(0) == 19);
    CHECK(!m.can_request(14)); // two in flight
    CHECK(m.can_request(15));  // the first arrived
    CHECK(m.outstanding(19) == 0);
    CHECK(m.bytes_read() == 128);
}

TEST_CASE("timing: one outstanding miss: a pixel with two missing lines waits for the first") {
    // Pixel 0 touches lines 1 and 2, cold; max_outstanding 1. Tag check at cycle 26 (issue 0,
    // perspective 1, lod 18, address 24, tag 26): line 1 requested, arrives 26 + 1 + 204 =
    // 231; line 2 waits for the slot (cycles 27 … 230: 204 stall cycles), is requested at 231
    // and arrives 231 + 205 = 436. The read stage takes the pixel at 436, the filter at 437,
    // and it retires at 437 + 4 − 1 = 440: 441 cycles.
    HardwareConfig cfg;
    cfg.memory_max_outstanding = 1;
    const TimingStats s = run_pixels(cfg, 1, {1, 2}, 1, false);
    CHECK(s.cycles == 441);
    CHECK(s.stage("tag")->stall == 204);
    CHECK(s.cache_misses == 2);
}

TEST_CASE("timing: latency percentiles by nearest rank") {
    LatencyHistogram h;
    for (int l = 1; l <= 100; ++l) h.add(std::uint64_t(l));
    CHECK(h.percentile(0.5) == 50);
    CHECK(h.percentile(0.9) == 90);
    CHECK(h.percentile(0.99) == 99);
    CHECK(h.max() == 100);
}

TEST_CASE("timing: a pixel's line list holds the 32 lines a pixel can touch, no more") {
    // 4 lookups (texture, contour shape, inside, outside) × 2 levels × 4 texels.
    LineList l;
    for (std::uint64_t k = 0; k < 32; ++k) l.add_distinct(k);
    for (std::uint64_t k = 0; k < 32; ++k) l.add_distinct(k); // already there: no change
    CHECK(l.size() == 32);
    CHECK(l[31] == 31);
    CHECK_THROWS_AS(l.add_distinct(32), std::length_error);
    l.clear();
    CHECK(l.empty());
}

TEST_CASE("timing: skipping idle cycles changes no cycle and no statistic") {
    // Cases with long waits (misses with one or two slots, a slow memory, a one-entry
    // fragment FIFO, trilinear with one unit): every retire cycle and every statistic with
    // idle cycles jumped over equals stepping every cycle.
    struct Case {
        int max_outstanding, fragment_fifo, fifo_depth, latency, passes;
        std::vector<std::uint64_t> lines;
    };
    const Case cases[] = {{1, 256, 4, 200, 1, {1, 2}},
                          {2, 8, 4, 50, 2, {1, 2, 3, 4, 5}},
                          {32, 1, 1, 200, 2, {7}},
                          {1, 3, 2, 1000, 1, {1, 2, 3}},
                          {4, 256, 4, 0, 2, {1, 9, 17, 25, 33}}};
    for (const Case& c : cases) {
        HardwareConfig cfg;
        cfg.memory_max_outstanding = c.max_outstanding;
        cfg.timing_fragment_fifo = c.fragment_fifo;
        cfg.timing_fifo_depth = c.fifo_depth;
        cfg.memory_latency = c.latency;
        cfg.cache_size_kib = 1; // 16 lines: the line numbers above evict one another
        cfg.cache_ways = 1;
        for (int n : {1, 7, 40}) {
            INFO("outstanding " << c.max_outstanding << " fragment " << c.fragment_fifo << " n "
                                << n);
            std::vector<TimedPixel> a, b;
            const TimingStats sa = run_pixels(cfg, n, c.lines, c.passes, false, &a, true);
            const TimingStats sb = run_pixels(cfg, n, c.lines, c.passes, false, &b, false);
            CHECK(to_json(sa).dump() == to_json(sb).dump());
            REQUIRE(a.size() == b.size());
            for (std::size_t k = 0; k < a.size(); ++k) {
                CHECK(a[k].issue == b[k].issue);
                CHECK(a[k].retire == b[k].retire);
                CHECK(a[k].all_hits == b[k].all_hits);
            }
        }
    }
}

// Free forms (docs/timing.md "Free forms"), default knobs: volume.cordic_iterations 16,
// timing.cordic_per_cycle 2, timing.sqrt_per_cycle 4: a CORDIC is busy C = ⌈16/2⌉ = 8 cycles,
// a square root S = ⌈30/4⌉ = 8.
//   mapping unit: linear L 1, II 1; cylindrical L = 2 + max(C, S) = 10, II max(C, S) = 8;
//                 spherical L = 2 + S + C = 18, II 8
//   curved-surface LOD: linear 3 + 3 + 1 = 7; angular 3 (the squares) + 3 + 3 + 1 = 10
//   Phong, shininess n, one light: P = bit_width(n) − 1 + popcount(n) − 1 multiplies for the
//   power; (5 + P)·3 + 6: n = 16 → P = 4, 33; n = 1 → 21; n = 1023 → P = 18, 75; each further
//   light + 1 cycle, II = lights.
namespace {

TimingStats run_freeform(const HardwareConfig& cfg, int n, const FreeformWork& ff, int passes,
                         int max_phong) {
    TimingModel m(cfg, false, true, max_phong);
    m.cache().warm(7);
    int issued = 0;
    return m.run(
        [&](TimedPixel& x) {
            if (issued == n) return false;
            x.x = issued++;
            x.y = 0;
            x.work.lines.push_back(7);
            x.work.filter_passes = passes;
            x.work.freeform = ff;
            return true;
        },
        {});
}

} // namespace

TEST_CASE("timing: the free-form stages' latencies and IIs follow the configuration") {
    HardwareConfig cfg;
    const StageTiming t = stage_timing(cfg);
    CHECK(t.cordic == 8);
    CHECK(t.sqrt == 8);
    CHECK(t.mapping_latency(VolumeMapping::Linear) == 1);
    CHECK(t.mapping_interval(VolumeMapping::Linear) == 1);
    CHECK(t.mapping_latency(VolumeMapping::Cylindrical) == 10);
    CHECK(t.mapping_interval(VolumeMapping::Cylindrical) == 8);
    CHECK(t.mapping_latency(VolumeMapping::Spherical) == 18);
    CHECK(t.mapping_latency(VolumeMapping::SphericalColatitude) == 18);
    CHECK(t.mapping_interval(VolumeMapping::Spherical) == 8);
    CHECK(t.surface_lod_latency(VolumeMapping::Linear) == 7);
    CHECK(t.surface_lod_latency(VolumeMapping::Cylindrical) == 10);
    CHECK(t.phong_latency(16, 1) == 33);
    CHECK(t.phong_latency(16, 3) == 35);
    CHECK(t.phong_latency(1, 1) == 21);
    CHECK(t.phong_latency(1023, 1) == 75);
    // The CORDIC's precision: 24 iterations are C = 12 cycles (spherical L 2 + 8 + 12 = 22,
    // II 12), 8 iterations C = 4 (L 14, II max(4, 8) = 8: the root bounds it).
    cfg.volume_cordic_iterations = 24;
    CHECK(stage_timing(cfg).mapping_latency(VolumeMapping::Spherical) == 22);
    CHECK(stage_timing(cfg).mapping_interval(VolumeMapping::Spherical) == 12);
    cfg.volume_cordic_iterations = 8;
    CHECK(stage_timing(cfg).mapping_latency(VolumeMapping::Spherical) == 14);
    CHECK(stage_timing(cfg).mapping_interval(VolumeMapping::Spherical) == 8);
    // Without the interpolation multiply the LOD loses one multiply: 10 − 3.
    cfg.lod_log2_interpolate = 0;
    CHECK(stage_timing(cfg).surface_lod_latency(VolumeMapping::Spherical) == 7);
}

TEST_CASE("timing: N spherical free-form pixels: the mapping unit's II 8, latency 36") {
    // ΣL = 18 (mapping) + 10 (curved LOD) + 2 + 1 + 1 + 4 = 36. The mapping unit takes pixel
    // k at 1 + 8k (II 8), everything after it keeps up, so it retires at 1 + 8k + 36 − 1:
    // cycles = 8(N − 1) + 36 + 1 = 8N + 29.
    const HardwareConfig cfg;
    FreeformWork ff;
    ff.present = true;
    ff.mapping = VolumeMapping::Spherical;
    ff.surface_lod = true;
    for (int n : {1, 2, 40}) {
        const TimingStats s = run_freeform(cfg, n, ff, 1, 0);
        CHECK(s.cycles == std::uint64_t(8 * n + 29));
        CHECK(s.stage("perspective")->issue_cycles == std::uint64_t(8 * n));
    }
    TimingModel m(cfg, false, true, 0);
    PixelWork w;
    w.lines.push_back(7);
    w.filter_passes = 1;
    w.freeform = ff;
    CHECK(m.unloaded_latency(w) == 36);
    // A planar pixel through the same model: the planar latencies (31).
    w.freeform = {};
    CHECK(m.unloaded_latency(w) == kBilinearLatency);
}

TEST_CASE("timing: a chain's 3D lookups and Phong: 2 passes per lookup, Phong after the filter") {
    // Linear mapping (L 1, II 1), textured (curved LOD 7), trilinear (2 passes) plus a chain of
    // 3 lookups (2 passes each): 8 passes, filter II 8; latency 4 + 8 − 1 + 33 (Phong n = 16,
    // one light) = 44. ΣL = 1 + 7 + 2 + 1 + 1 + 44 = 56. The filter takes pixel 0 at
    // 1 + 1 + 7 + 2 + 1 + 1 = 13 and pixel k at 13 + 8k, retiring at 13 + 8k + 44 − 1:
    // cycles = 8(N − 1) + 56 + 1 = 8N + 49.
    const HardwareConfig cfg;
    FreeformWork ff;
    ff.present = true;
    ff.mapping = VolumeMapping::Linear;
    ff.surface_lod = true;
    ff.volume_lookups = 3;
    ff.phong_lights = 1;
    ff.shininess = 16;
    const int n = 30;
    const TimingStats s = run_freeform(cfg, n, ff, 2 + 2 * 3, 33);
    CHECK(s.cycles == std::uint64_t(8 * n + 49));
    CHECK(s.stage("filter")->issue_cycles == std::uint64_t(8 * n));
    CHECK(s.latency.max() >= 56);
    // Without Phong: 8N + 49 − 33.
    ff.phong_lights = 0;
    CHECK(run_freeform(cfg, n, ff, 8, 0).cycles == std::uint64_t(8 * n + 16));
}
