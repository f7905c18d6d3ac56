// `texsim render` and `texsim trace`: run a scene through the testbench, and on request through
// the timing model (sim/timing, docs/timing.md).
#include <optional>
#include <ostream>

#include "cli/commands.hpp"
#include "cli/option_ranges.hpp"
#include "testbench/pending_file.hpp"
#include "testbench/testbench.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"
#include "timing/frame_timing.hpp"
#include "timing/timing_study.hpp"
#include "timing/vcd_writer.hpp"

namespace texsim::cli {

namespace {

struct RenderArgs {
    std::string scene, exr, trace;
    bool check = false, quiet = false;
    bool timing = false;
    std::string stats_json, vcd, vcd_window;
    std::vector<std::string> sets; // "group.key=value"
    std::string resolution;        // "WxH" overrides camera.resolution
    std::string rows;              // "A:B": only scanlines A … B − 1 (`trace --rows`)
    std::string band;              // "K/N": band K of N equal row bands (`trace --band`)
    int threads = 0;               // 0: default_threads()
    // The output options as parsed (given or not: `-o ""` is an error, no option is none).
    CLI::Option *output = nullptr, *trace_option = nullptr, *stats_option = nullptr,
                *vcd_option = nullptr;
    std::string RenderArgs::*output_member = nullptr;

    std::vector<NamedOutput> outputs() const {
        std::vector<NamedOutput> o;
        const auto add = [&](const CLI::Option* opt, const char* name, const std::string& path) {
            if (opt && opt->count() > 0) o.push_back({name, path});
        };
        add(output, "-o", this->*output_member);
        if (output_member != &RenderArgs::trace) add(trace_option, "--trace", trace);
        add(stats_option, "--stats", stats_json);
        add(vcd_option, "--vcd", vcd);
        return o;
    }
};

// The files a run reads: the scene, its hardware file, its image and DDS textures and height
// images.
std::vector<std::string> scene_inputs(const Scene& s) {
    std::vector<std::string> in{s.file};
    if (!s.hardware_file.empty()) in.push_back(s.hardware_file);
    for (const TextureDesc& t : s.textures)
        if (t.kind == TextureKind::Image || t.kind == TextureKind::Dds) in.push_back(t.file);
    for (const Object& o : s.objects)
        if (!o.heights.file.empty()) in.push_back(o.heights.file);
    return in;
}

struct CycleWindow {
    std::uint64_t first = 0, last = 999;
};

std::uint64_t parse_cycle(const std::string& s, const std::string& option,
                          const std::string& value) {
    if (s.empty() || s.size() > 18 || s.find_first_not_of("0123456789") != std::string::npos)
        throw InputError(option, "bad value '" + value + "' (expected FIRST:LAST, cycles)");
    return std::stoull(s);
}

CycleWindow parse_window(const std::string& v) {
    const std::string option = "--vcd-window";
    const std::size_t colon = v.find(':');
    if (colon == std::string::npos)
        throw InputError(option, "bad value '" + v + "' (expected FIRST:LAST, cycles)");
    CycleWindow w;
    w.first = parse_cycle(v.substr(0, colon), option, v);
    w.last = parse_cycle(v.substr(colon + 1), option, v);
    if (w.first > w.last) throw InputError(option, "bad value '" + v + "': FIRST is after LAST");
    return w;
}

// "A:B" with 0 ≤ A ≤ B ≤ height: the row band `texsim trace --rows` writes.
RowBand parse_rows(const std::string& v, int height) {
    const auto bad = [&](const std::string& why) {
        return InputError("--rows", "bad value '" + v + "' (" + why + ")");
    };
    const std::size_t colon = v.find(':');
    const auto number = [&](const std::string& s) {
        if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos)
            throw bad("expected A:B, scanlines A … B − 1 of the frame");
        return std::stoi(s);
    };
    if (colon == std::string::npos) throw bad("expected A:B, scanlines A … B − 1 of the frame");
    RowBand b{number(v.substr(0, colon)), number(v.substr(colon + 1))};
    if (b.first > b.end) throw bad("A is after B");
    if (b.end > height) throw bad("B is beyond the frame's " + std::to_string(height) + " rows");
    return b;
}

// "K/N" with 0 ≤ K < N: rows ⌊K·H/N⌋ … ⌊(K+1)·H/N⌋ − 1, so the N bands tile the frame.
RowBand parse_band(const std::string& v, int height) {
    const auto bad = [&] {
        return InputError("--band",
                          "bad value '" + v + "' (expected K/N, band K of N, 0 ≤ K < N ≤ 65536)");
    };
    const std::size_t slash = v.find('/');
    const auto number = [&](const std::string& s) {
        if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos)
            throw bad();
        return std::stoll(s);
    };
    if (slash == std::string::npos) throw bad();
    const long long k = number(v.substr(0, slash)), n = number(v.substr(slash + 1));
    if (n < 1 || n > 65536 || k >= n) throw bad();
    return RowBand{int(k * height / n), int((k + 1) * height / n)};
}

// Counts the trace records of the rows before a band into the band's trailer.
class RecordCountSink : public FrameSink {
public:
    explicit RecordCountSink(TraceSink& t) : trace_(t) {}
    void pixel(const PixelResult& px) override { records += trace_.count(px); }
    std::uint64_t records = 0;

private:
    TraceSink& trace_;
};

} // namespace

void apply_sets(Scene& scene, const std::vector<std::string>& sets) {
    for (const std::string& s : sets) {
        const std::size_t eq = s.find('=');
        const KnobInfo* k = eq == std::string::npos ? nullptr : find_knob(s.substr(0, eq));
        if (!k)
            throw InputError("--set", "bad value '" + s +
                                          "' (expected KNOB=VALUE, a knob "
                                          "of `texsim config`)");
        scene.hardware.*(k->member) = parse_knob_value(*k, s.substr(eq + 1), "--set " + s);
    }
    if (!sets.empty()) check_config_consistency(scene.hardware, "--set");
}

void apply_resolution(Scene& scene, const std::string& v) {
    if (v.empty()) return;
    const std::size_t x = v.find('x');
    const auto number = [&](const std::string& s) {
        if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos)
            return -1;
        const int n = std::stoi(s);
        return n >= 1 && n <= 16384 ? n : -1;
    };
    const int w = x == std::string::npos ? -1 : number(v.substr(0, x));
    const int h = x == std::string::npos ? -1 : number(v.substr(x + 1));
    if (w < 0 || h < 0)
        throw InputError("--resolution", "bad value '" + v + "' (expected WxH, 1 … 16384 each)");
    scene.camera.width = w;
    scene.camera.height = h;
}

namespace {

int render(const RenderArgs& a, std::ostream& out, std::ostream& err) {
    // Options and outputs are checked before any work starts.
    std::optional<CycleWindow> window;
    if (!a.vcd_window.empty()) {
        if (a.vcd.empty()) throw InputError("--vcd-window", "needs --vcd FILE");
        window = parse_window(a.vcd_window);
    }
    // Outputs: none empty, no two the same file, none an input (pending_file.hpp); when one is
    // the standard output, the reports go to stderr.
    const std::vector<NamedOutput> outputs = a.outputs();
    check_outputs(outputs, {a.scene});
    std::ostream& report = writes_stdout(outputs) ? err : out;
    if (!a.exr.empty()) ExrSink::date_time(); // a bad SOURCE_DATE_EPOCH, before any work
    Scene scene = load_scene(a.scene);
    check_outputs(outputs, scene_inputs(scene));
    apply_sets(scene, a.sets);
    apply_resolution(scene, a.resolution);
    const int height = scene.camera.height;
    if (!a.rows.empty() && !a.band.empty())
        throw InputError("--band", "give either --rows or --band, not both");
    const RowBand band = !a.rows.empty()   ? parse_rows(a.rows, height)
                         : !a.band.empty() ? parse_band(a.band, height)
                                           : RowBand{0, height};
    const Pipeline pipeline(scene);
    const int threads = a.threads > 0 ? a.threads : default_threads();

    const bool run_timing = a.timing || !a.stats_json.empty() || !a.vcd.empty();
    std::optional<timing::FrameTiming> frame_timing;
    std::optional<timing::VcdObserver> vcd;
    if (run_timing) {
        if (!a.vcd.empty()) {
            const CycleWindow w = window.value_or(CycleWindow{});
            vcd.emplace(a.vcd, w.first, w.last);
        }
        // The timing model needs no goldens: the functional model alone (same bits). A row band
        // runs it over the whole frame: its cycles are those of the one-process trace.
        const Pipeline functional(scene, PipelineOptions{false});
        frame_timing = timing::run_frame_timing(functional, vcd ? &*vcd : nullptr);
    }

    // Every output goes to a temporary first; run_frame publishes them all only when every
    // one is complete, so a failure leaves none (the VCD and the statistics included).
    std::vector<FrameSink*> sinks;
    StatsSink stats(pipeline);
    sinks.push_back(&stats);
    std::optional<PendingFile> stats_file;
    std::optional<PendingFileSink> vcd_sink, stats_sink;
    if (vcd) sinks.push_back(&vcd_sink.emplace(vcd->file()));
    if (!a.stats_json.empty()) {
        timing::write_timing_json(frame_timing->stats, stats_file.emplace(a.stats_json));
        sinks.push_back(&stats_sink.emplace(*stats_file));
    }
    std::optional<ExrSink> exr;
    std::optional<TraceSink> trace;
    if (!a.exr.empty()) sinks.push_back(&exr.emplace(pipeline, a.exr));
    if (!a.trace.empty()) {
        // The header goes with the first rows and the trailer with the last; an empty band
        // (A = B, as band K/N is when N exceeds the height) has neither, so that the bands of
        // a frame concatenated have each exactly once.
        const trace::Writer::Piece piece{band.first == 0 && band.end > 0,
                                         band.end == height && band.first < band.end};
        sinks.push_back(&trace.emplace(pipeline, a.trace,
                                       frame_timing ? &frame_timing->cycles : nullptr, piece));
        if (piece.trailer && band.first > 0) {
            // The last band's trailer counts every record of the trace: those of the rows
            // before it are counted (the functional model alone, nothing written).
            const Pipeline functional(scene, PipelineOptions{false});
            RecordCountSink earlier(*trace);
            run_frame(functional, {&earlier}, nullptr, threads, RowBand{0, band.first});
            trace->add_earlier_records(earlier.records);
        }
    }
    run_frame(pipeline, sinks, a.quiet ? nullptr : &err, threads, band);
    if (!a.quiet) stats.stats.print(report);
    const bool ok = stats.stats.passed();
    report << (ok ? "accuracy: all targets met\n" : "accuracy: targets MISSED\n");
    if (a.timing) timing::print_timing_stats(frame_timing->stats, report);
    for (const std::string* f : {&a.stats_json, &a.vcd, &a.exr, &a.trace})
        if (!f->empty()) report << "wrote " << *f << "\n";
    return (a.check && !ok) ? 1 : 0;
}

// The options `render` and `trace` share; `output` is where -o goes (the EXR or the trace).
std::shared_ptr<RenderArgs> add_render_options(CLI::App* sub, std::string RenderArgs::*output,
                                               const std::string& output_help) {
    auto a = std::make_shared<RenderArgs>();
    sub->add_option("SCENE", a->scene, "Scene file (JSON)")->required();
    a->output_member = output;
    a->output = sub->add_option("-o,--output", (*a).*output, output_help)->required();
    sub->add_flag("--check", a->check, "Exit 1 if an accuracy target of SPEC §7 is missed");
    sub->add_flag("-q,--quiet", a->quiet, "No progress and no error table");
    sub->add_flag("--timing", a->timing,
                  "Also run the cycle-accurate timing model and print its statistics "
                  "(docs/timing.md); the trace then has a per-pixel `timing` stage");
    a->stats_option = sub->add_option("--stats", a->stats_json,
                                      "Write the timing statistics as JSON to this file");
    a->vcd_option =
        sub->add_option("--vcd", a->vcd, "Write a VCD waveform of the timing model's handshakes");
    sub->add_option("--vcd-window", a->vcd_window,
                    "Cycles FIRST:LAST the VCD covers (default 0:999)");
    sub->add_option("--set", a->sets,
                    "Override a hardware knob, KNOB=VALUE (e.g. memory.latency=0); repeatable");
    sub->add_option("--resolution", a->resolution,
                    "Override the camera's resolution, WxH (e.g. 3840x2160)");
    sub->add_option("--threads", a->threads,
                    "Threads evaluating scanlines (default: the hardware's concurrency, 1 if "
                    "unknown); output is bit-identical for any count")
        ->check(within(kThreads));
    return a;
}

} // namespace

void add_render_commands(CLI::App& app, std::vector<Command>& commands) {
    {
        auto* sub = app.add_subcommand(
            "render", "Render a scene through the bit-exact model and its golden model; write an "
                      "EXR with RGBA plus one channel per stage value and per-stage error, and "
                      "print the per-stage error table");
        auto a = add_render_options(sub, &RenderArgs::exr, "EXR file to write");
        a->trace_option =
            sub->add_option("--trace", a->trace,
                            "Also write the stage trace to this file (zstd if it ends in .zst)");
        commands.push_back(
            {sub, [a](std::ostream& out, std::ostream& err) { return render(*a, out, err); }});
    }
    {
        auto* sub = app.add_subcommand(
            "trace", "Write the stage trace of a scene: one record per pixel per stage, every "
                     "fixed-point field in hex (docs/trace_format.md)");
        auto a = add_render_options(sub, &RenderArgs::trace,
                                    "Trace file to write (zstd-compressed if it ends in .zst)");
        sub->add_option("--rows", a->rows,
                        "Only scanlines A … B−1, A:B: a row band of the trace. The bands of a "
                        "frame concatenated in order are its trace byte for byte (the first has "
                        "the header, the last the trailer; docs/regression.md \"Sharding\")");
        sub->add_option("--band", a->band,
                        "Band K of N equal row bands, K/N (0-based): the rows ⌊K·H/N⌋ … "
                        "⌊(K+1)·H/N⌋−1 as with --rows");
        commands.push_back(
            {sub, [a](std::ostream& out, std::ostream& err) { return render(*a, out, err); }});
    }
    {
        auto* sub = app.add_subcommand(
            "timing-study", "Latency hiding by fragment FIFO depth and texel-cache hit rate by "
                            "layout, raster order and cache size; writes Markdown and SVG plots "
                            "(docs/timing_study.md)");
        auto o = std::make_shared<timing::StudyOptions>();
        sub->add_option("SCENES", o->scenes, "Scene files")->required();
        sub->add_option("--markdown", o->markdown, "Markdown file to write")->required();
        sub->add_option("--images", o->image_dir, "Folder for the SVG plots")->required();
        sub->add_option("--image-link", o->image_link,
                        "How the Markdown links to that folder (default img)");
        sub->add_option("--divide", o->divide, "Divide the scenes' resolution by this")
            ->check(within(kDivide));
        commands.push_back({sub, [o](std::ostream& out, std::ostream& err) {
                                timing::run_timing_study(*o, err);
                                const bool to_stdout = writes_stdout({{"--markdown", o->markdown}});
                                (to_stdout ? err : out) << "wrote " << o->markdown << "\n";
                                return 0;
                            }});
    }
}

} // namespace texsim::cli
