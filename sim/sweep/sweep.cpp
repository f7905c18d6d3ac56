#include "sweep/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <mutex>
#include <ostream>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "regress/jobs.hpp"
#include "sweep/sweep_math.hpp"
#include "sweep/sweep_output.hpp"
#include "testbench/error_stats.hpp"
#include "testbench/pending_file.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"
#include "timing/frame_timing.hpp"
#include "timing/timing_model.hpp"
#include "verify/verifier.hpp"

namespace texsim::sweep {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t end = s.find(sep, start);
        out.push_back(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
        if (end == std::string::npos) return out;
        start = end + 1;
    }
}

std::string column_name(const std::string& stat_name) {
    std::string c = stat_name;
    std::replace(c.begin(), c.end(), ' ', '_');
    return c;
}

// The error axis's value of a point; NaN when the stage saw no pixel (never on the front).
double error_value(const PointResult& p, const std::string& column) {
    if (column == "inv_psnr") return std::isinf(p.psnr_db) ? 0.0 : 1.0 / p.psnr_db;
    for (const StageError& e : p.errors) {
        if (e.count == 0) continue;
        if (column == e.column + "_max") return e.max;
        if (column == e.column + "_mean") return e.mean;
    }
    return std::numeric_limits<double>::quiet_NaN();
}

double cost_value(const PointResult& p, const std::string& cost) {
    return cost == "latency" ? double(p.latency) : p.cycles_per_pixel;
}

// The folder can be created or written: it is a writable folder, or its nearest existing
// ancestor is.
void check_output_dir(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path p = fs::absolute(fs::path(dir), ec);
    if (ec) throw InputError(dir, "bad output folder");
    if (fs::exists(p, ec) && !fs::is_directory(p, ec))
        throw InputError(dir, "output path exists and is not a folder");
    while (!fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
    if (!fs::is_directory(p, ec)) throw InputError(dir, "output folder cannot be created");
    if (::access(p.c_str(), W_OK) != 0)
        throw InputError(dir, "output folder is not writable (" + p.string() + ")");
}

PointResult run_point(const Scene& base, const HardwareConfig& cfg) {
    const auto start = std::chrono::steady_clock::now();
    Scene scene = base;
    scene.hardware = cfg;
    const Pipeline pipeline(scene);
    ErrorStats stats(pipeline);
    Psnr psnr;
    verify::Verifier vulkan(pipeline, verify::vulkan_profile());
    verify::Verifier d3d11(pipeline, verify::d3d11_profile());
    // Only asked for unloaded_latency(): the sum of the stage latencies of one transaction.
    const timing::TimingModel probe(cfg, pipeline.has_contour());
    std::uint64_t latency = 0;
    // The timing model walks the functional model once; each retired pixel (in raster order,
    // which for timing.raster = scanline is the order of `texsim render`) feeds the stats.
    const timing::FrameTiming frame =
        timing::run_frame_timing(pipeline, nullptr, [&](const timing::Transaction& x) {
            stats.add(x.result);
            psnr.add(x.result.color, x.result.color_e2e);
            vulkan.add(x.result);
            d3d11.add(x.result);
            latency = std::max(latency, probe.unloaded_latency(x));
        });
    PointResult r;
    r.config = cfg;
    for (const ErrorStat& s : stats.stats())
        r.errors.push_back({column_name(s.name), s.count, s.max, s.mean()});
    r.psnr_db = psnr.db();
    r.vulkan_conform = vulkan.report().fraction_conforming();
    r.d3d11_conform = d3d11.report().fraction_conforming();
    r.pixels = frame.stats.pixels;
    r.cycles = frame.stats.cycles;
    r.cycles_per_pixel = r.pixels ? double(r.cycles) / double(r.pixels) : 0.0;
    r.latency = latency;
    r.latency_mean = frame.stats.latency.mean();
    r.table_bits = table_bits(cfg);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

// A point's result as a task publishes it (DIR/points/I.json): every double as its bit
// pattern, so the collector's outputs are the bytes a local sweep writes.
std::string point_json(const PointResult& p, int attempt) {
    const auto bits = [](double d) { return std::bit_cast<std::uint64_t>(d); };
    nlohmann::json errors = nlohmann::json::array();
    for (const StageError& e : p.errors)
        errors.push_back({e.column, e.count, bits(e.max), bits(e.mean)});
    const nlohmann::json j = {{"attempt", attempt},
                              {"errors", errors},
                              {"psnr_db", bits(p.psnr_db)},
                              {"vulkan_conform", bits(p.vulkan_conform)},
                              {"d3d11_conform", bits(p.d3d11_conform)},
                              {"pixels", p.pixels},
                              {"cycles", p.cycles},
                              {"cycles_per_pixel", bits(p.cycles_per_pixel)},
                              {"latency", p.latency},
                              {"latency_mean", bits(p.latency_mean)},
                              {"table_bits", p.table_bits},
                              {"seconds", bits(p.seconds)}};
    return j.dump() + "\n";
}

// The point file of `attempt` into r (whose values and config the collector set); false if
// there is none from that attempt (the task was killed or failed before publishing it).
bool read_point(const std::string& path, int attempt, PointResult& r) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object() || j.value("attempt", -1) != attempt) return false;
    const auto dbl = [](const nlohmann::json& v) {
        return std::bit_cast<double>(v.get<std::uint64_t>());
    };
    r.errors.clear();
    for (const nlohmann::json& e : j.at("errors"))
        r.errors.push_back(
            {e.at(0).get<std::string>(), e.at(1).get<std::size_t>(), dbl(e.at(2)), dbl(e.at(3))});
    r.psnr_db = dbl(j.at("psnr_db"));
    r.vulkan_conform = dbl(j.at("vulkan_conform"));
    r.d3d11_conform = dbl(j.at("d3d11_conform"));
    r.pixels = j.at("pixels").get<std::uint64_t>();
    r.cycles = j.at("cycles").get<std::uint64_t>();
    r.cycles_per_pixel = dbl(j.at("cycles_per_pixel"));
    r.latency = j.at("latency").get<std::uint64_t>();
    r.latency_mean = dbl(j.at("latency_mean"));
    r.table_bits = j.at("table_bits").get<std::uint64_t>();
    r.seconds = dbl(j.at("seconds"));
    return true;
}

// The command a point's task runs: this sweep's options, and --point.
std::vector<std::string> point_argv(const SweepOptions& o, int attempt) {
    std::vector<std::string> a{jobs::self_path(), "sweep", o.scene, "-o", o.out_dir};
    for (const std::string& v : o.vary) a.insert(a.end(), {"--vary", v});
    for (const std::string& v : o.sets) a.insert(a.end(), {"--set", v});
    a.insert(a.end(), {"--divide", std::to_string(o.divide), "--error", o.error, "--cost", o.cost,
                       "--point", jobs::kTaskId, "--attempt", std::to_string(attempt)});
    return a;
}

// Runs the points as Slurm job arrays (SweepOptions::slurm) and reads their results.
void run_points_on_slurm(const SweepOptions& o, std::vector<PointResult>& points,
                         std::ostream& progress) {
    namespace fs = std::filesystem;
    for (const char* sub : {"/points", "/logs"}) {
        std::error_code ec;
        fs::create_directories(o.out_dir + sub, ec);
        if (ec) throw InputError(o.out_dir + sub, "cannot create the folder: " + ec.message());
    }
    const auto point_file = [&](std::size_t i) {
        return o.out_dir + "/points/" + std::to_string(i) + ".json";
    };
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < points.size(); ++i) {
        std::error_code ec; // a file of an earlier sweep is not this one's
        fs::remove(point_file(i), ec);
        todo.push_back(i);
    }
    for (int round = 1; !todo.empty() && round <= o.retries + 1; ++round) {
        const int status = jobs::run_slurm_array({"texsim-sweep", todo, point_argv(o, round),
                                                  o.out_dir + "/logs", o.sbatch_args, round});
        std::vector<std::size_t> again;
        for (const std::size_t i : todo)
            if (!read_point(point_file(i), round, points[i])) again.push_back(i);
        progress << "sweep: Slurm round " << round << ": " << (todo.size() - again.size()) << "/"
                 << todo.size() << " points done (sbatch status " << status << ")\n";
        todo = again;
    }
    if (!todo.empty())
        throw InputError(point_file(todo.front()),
                         std::to_string(todo.size()) + " points without a result after " +
                             std::to_string(o.retries + 1) + " Slurm rounds (logs in " + o.out_dir +
                             "/logs)");
}

std::string describe_point(const std::vector<VariedKnob>& axes, const PointResult& p) {
    std::string s;
    for (std::size_t k = 0; k < axes.size(); ++k)
        s += (k ? " " : "") + axes[k].knob->name() + "=" + axes[k].knob->value_name(p.values[k]);
    return s.empty() ? "(no knob varied)" : s;
}

} // namespace

VariedKnob parse_vary(const std::string& text) {
    const std::string where = "--vary " + text;
    const std::size_t eq = text.find('=');
    VariedKnob v;
    v.knob = eq == std::string::npos ? nullptr : find_knob(text.substr(0, eq));
    if (!v.knob)
        throw InputError(where, "expected KNOB=V1,V2,… with a knob of `texsim config` "
                                "(`texsim sweep --help` lists them)");
    for (const std::string& value : split(text.substr(eq + 1), ',')) {
        if (value.empty())
            throw InputError(where, "knob " + v.knob->name() + ": empty value in the list");
        const std::int64_t x = parse_knob_value(*v.knob, value, where);
        if (std::find(v.values.begin(), v.values.end(), x) != v.values.end())
            throw InputError(where,
                             "knob " + v.knob->name() + ": value '" + value + "' is listed twice");
        v.values.push_back(x);
    }
    return v;
}

std::uint64_t table_bits(const HardwareConfig& c) {
    return (std::uint64_t(1) << c.persp_seed_index_bits) * std::uint64_t(c.persp_seed_bits) +
           ((std::uint64_t(1) << c.lod_log2_table_bits) + 1) * std::uint64_t(c.lod_log2_frac_bits);
}

std::vector<std::string> error_columns(const ErrorStats& stats) {
    std::vector<std::string> out;
    for (const ErrorStat& s : stats.stats()) {
        out.push_back(column_name(s.name) + "_max");
        out.push_back(column_name(s.name) + "_mean");
    }
    out.push_back("inv_psnr");
    return out;
}

std::vector<PointResult> run_sweep(const SweepOptions& o, std::ostream& progress) {
    // Check every option before the first point runs.
    std::vector<VariedKnob> axes;
    for (const std::string& v : o.vary) {
        VariedKnob k = parse_vary(v);
        for (const VariedKnob& a : axes)
            if (a.knob == k.knob)
                throw InputError("--vary " + v, "knob " + k.knob->name() + " is varied twice");
        axes.push_back(std::move(k));
    }
    if (axes.empty()) throw InputError("--vary", "at least one --vary KNOB=V1,V2,… is needed");
    if (o.cost != "cycles_per_pixel" && o.cost != "latency")
        throw InputError("--cost " + o.cost, "expected cycles_per_pixel or latency");
    if (o.divide < 1) throw InputError("--divide", "must be at least 1");
    if (o.jobs < 1) throw InputError("--jobs", "must be at least 1");
    std::uint64_t point_count = 1;
    for (const VariedKnob& a : axes) {
        point_count *= a.values.size(); // each factor ≤ a knob's range: no overflow below the cap
        if (point_count > kMaxSweepPoints) break;
    }
    if (point_count > kMaxSweepPoints) {
        std::string product;
        for (const VariedKnob& a : axes)
            product += (product.empty() ? "" : " × ") + std::to_string(a.values.size());
        throw InputError("--vary", "the sweep has " + product + " points, more than the cap of " +
                                       std::to_string(kMaxSweepPoints));
    }
    if (o.out_dir.empty()) throw InputError("-o", "empty output folder");
    check_output_dir(o.out_dir);
    if (std::filesystem::is_directory(o.out_dir))
        check_outputs({{"-o", o.out_dir + "/sweep.csv"}, {"-o", o.out_dir + "/sweep.svg"}},
                      {o.scene});

    Scene base = load_scene(o.scene);
    base.camera.width = std::max(1, base.camera.width / o.divide);
    base.camera.height = std::max(1, base.camera.height / o.divide);
    for (const std::string& s : o.sets) {
        const std::size_t eq = s.find('=');
        const KnobInfo* k = eq == std::string::npos ? nullptr : find_knob(s.substr(0, eq));
        if (!k)
            throw InputError("--set " + s, "expected KNOB=VALUE with a knob of `texsim config`");
        for (const VariedKnob& a : axes)
            if (a.knob == k)
                throw InputError("--set " + s, "knob " + k->name() + " is also varied (--vary)");
        base.hardware.*(k->member) = parse_knob_value(*k, s.substr(eq + 1), "--set " + s);
    }

    {
        const Pipeline p(base);
        const std::vector<std::string> columns = error_columns(ErrorStats(p));
        if (std::find(columns.begin(), columns.end(), o.error) == columns.end())
            throw InputError("--error " + o.error, "expected an error column of sweep.csv "
                                                   "(NAME_max, NAME_mean) or inv_psnr");
    }

    std::vector<std::size_t> sizes;
    for (const VariedKnob& a : axes) sizes.push_back(a.values.size());
    const auto combos = cartesian_product(sizes);
    std::vector<HardwareConfig> configs;
    std::vector<PointResult> points(combos.size());
    for (std::size_t i = 0; i < combos.size(); ++i) {
        HardwareConfig c = base.hardware;
        std::string point; // "cache.ways=8, cache.size_kib=1", for an inconsistent point
        for (std::size_t k = 0; k < axes.size(); ++k) {
            points[i].values.push_back(axes[k].values[combos[i][k]]);
            c.*(axes[k].knob->member) = points[i].values.back();
            point += (k ? ", " : "") + axes[k].knob->name() + "=" +
                     axes[k].knob->value_name(points[i].values.back());
        }
        check_config_consistency(c, "--vary (sweep point " + point + ")"); // before any runs
        configs.push_back(c);
    }

    if (o.point >= 0) {
        // One task of a Slurm sweep: this point alone, published whole.
        if (std::size_t(o.point) >= points.size())
            throw InputError("--point", "no point " + std::to_string(o.point) + " (the sweep has " +
                                            std::to_string(points.size()) + ")");
        const std::size_t i = std::size_t(o.point);
        PointResult r = run_point(base, configs[i]);
        texsim::write_outputs(std::vector<OutputText>{
            {o.out_dir + "/points/" + std::to_string(i) + ".json", point_json(r, o.attempt)}});
        return {};
    }
    if (o.slurm) {
        run_points_on_slurm(o, points, progress);
        for (std::size_t i = 0; i < points.size(); ++i) {
            points[i].config = configs[i];
            points[i].is_default = configs[i] == base.hardware;
        }
    }

    // Points run on `jobs` threads; each has its own Pipeline and timing model.
    std::vector<std::exception_ptr> failures(o.slurm ? 0 : points.size());
    std::atomic<std::size_t> next{0};
    std::mutex progress_mutex;
    std::size_t done = 0;
    const auto worker = [&] {
        for (std::size_t i = next++; i < points.size(); i = next++) {
            try {
                std::vector<std::int64_t> values = points[i].values;
                points[i] = run_point(base, configs[i]);
                points[i].values = std::move(values);
                points[i].is_default = configs[i] == base.hardware;
                const std::lock_guard<std::mutex> lock(progress_mutex);
                progress << "sweep: point " << ++done << "/" << points.size() << ": "
                         << describe_point(axes, points[i]) << " (" << std::fixed
                         << std::setprecision(3) << points[i].seconds << std::defaultfloat
                         << " s)\n"
                         << std::flush;
            } catch (...) {
                failures[i] = std::current_exception();
                next = points.size(); // stop handing out points
            }
        }
    };
    const int threads = int(std::min<std::size_t>(std::size_t(o.jobs), failures.size()));
    if (threads == 1) {
        worker();
    } else if (threads > 1) {
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
        for (std::thread& t : pool) t.join();
    }
    for (const std::exception_ptr& f : failures)
        if (f) std::rethrow_exception(f);

    std::vector<ParetoPoint> pp;
    for (const PointResult& p : points)
        pp.push_back({error_value(p, o.error), cost_value(p, o.cost)});
    for (std::size_t i : pareto_front(pp)) points[i].on_front = true;

    SweepPlot plot;
    plot.title = std::filesystem::path(o.scene).stem().string() + " (" +
                 std::to_string(base.camera.width) + "×" + std::to_string(base.camera.height) +
                 "): " + o.error + " against " + o.cost;
    plot.error_label = o.error + (o.error == "inv_psnr" ? " (1/dB)" : " (LSB)");
    plot.cost_label = o.cost == "latency" ? "pipeline latency (cycles)" : "cycles per pixel";
    for (std::size_t k = 0; k < axes.size(); ++k)
        plot.label_key += (k ? ", " : "") + axes[k].knob->name();
    for (std::size_t i = 0; i < points.size(); ++i) {
        plot.points.push_back(pp[i]);
        std::string values;
        for (std::size_t k = 0; k < axes.size(); ++k)
            values += (k ? ", " : "") + axes[k].knob->value_name(points[i].values[k]);
        plot.labels.push_back(values);
        plot.on_front.push_back(points[i].on_front);
        plot.is_default.push_back(points[i].is_default);
    }
    write_outputs(o.out_dir, to_csv(axes, points, o.wall_clock), plot);
    return points;
}

} // namespace texsim::sweep
