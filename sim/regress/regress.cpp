// `texsim regress` (regress.hpp, docs/regression.md).
#include "regress/regress.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/strict_json.hpp"
#include "plot/svg_plot.hpp"
#include "regress/jobs.hpp"
#include "testbench/pending_file.hpp"
#include "texsim/config.hpp"
#include "texsim/error.hpp"
#include "texsim/trace.hpp"

namespace texsim::regress {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxRetries = 10;
constexpr std::size_t kMaxItems = 100000;

bool is_item_name(const std::string& s) {
    return !s.empty() && s.size() <= 128 && std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
    });
}

// A task's name: its item's, and ".band-K" for band K of a sharded item.
std::string task_name(const Manifest& m, const Task& t) {
    const std::string& item = m.items[t.item].name;
    return t.band < 0 ? item : item + ".band-" + std::to_string(t.band);
}

std::string result_path(const std::string& dir, const std::string& name) {
    return dir + "/results/" + name + ".json";
}

struct Outcome {
    std::string status; // pass, fail, error
    int attempt = 0;
    std::string detail;
};

// The published result of `it`, if there is one (a file that does not parse is none: the task
// that wrote it cannot have published it, since results are renamed into place whole).
bool read_result(const std::string& dir, const std::string& name, Outcome& r) {
    std::ifstream in(result_path(dir, name), std::ios::binary);
    if (!in) return false;
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("status") || !j.contains("attempt"))
        return false;
    r.status = j["status"].get<std::string>();
    r.attempt = j["attempt"].get<int>();
    r.detail = j.value("detail", "");
    return true;
}

std::vector<std::string> task_argv(const Manifest& m, const std::string& self, const Options& o,
                                   const std::string& index, int attempt) {
    return {self,    "regress",   m.file,
            "--out", o.out_dir,   "--task",
            index,   "--attempt", std::to_string(attempt)};
}

// Local tasks: at most o.jobs at once; a task that ends without its result is run again.
void run_local(const Manifest& m, const Options& o, std::vector<std::size_t> todo,
               std::vector<int>& attempts, std::vector<std::string>& last_fault,
               const std::string& self) {
    std::map<pid_t, std::size_t> running;
    std::size_t next = 0;
    while (next < todo.size() || !running.empty()) {
        while (next < todo.size() && running.size() < static_cast<std::size_t>(o.jobs)) {
            const std::size_t i = todo[next++];
            ++attempts[i];
            const std::string log = o.out_dir + "/logs/" + task_name(m, m.tasks[i]) + ".log";
            const pid_t pid =
                jobs::spawn(task_argv(m, self, o, std::to_string(i), attempts[i]), log);
            if (pid < 0)
                throw InputError(self, "cannot start a task: " + std::string(std::strerror(errno)));
            running[pid] = i;
        }
        int st = 0;
        const pid_t pid = ::waitpid(-1, &st, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            throw InputError(self, "waitpid failed: " + std::string(std::strerror(errno)));
        }
        const auto it = running.find(pid);
        if (it == running.end()) continue;
        const std::size_t i = it->second;
        running.erase(it);
        Outcome r;
        if (read_result(o.out_dir, task_name(m, m.tasks[i]), r) && r.attempt == attempts[i])
            continue;
        last_fault[i] = "task exited with status " + std::to_string(jobs::shell_status(st));
        if (attempts[i] <= m.retries) todo.push_back(i);
    }
}

// Slurm: each round one job array of the tasks still without a result, `sbatch --wait`.
void run_slurm(const Manifest& m, const Options& o, std::vector<std::size_t> todo,
               std::vector<int>& attempts, std::vector<std::string>& last_fault,
               const std::string& self, std::ostream& err) {
    for (int round = 1; !todo.empty() && round <= m.retries + 1; ++round) {
        for (const std::size_t i : todo) attempts[i] = round;
        const int status = jobs::run_slurm_array({"texsim-regress", todo,
                                                  task_argv(m, self, o, jobs::kTaskId, round),
                                                  o.out_dir + "/logs", o.sbatch_args, round});
        err << "regress: Slurm round " << round << " (" << todo.size()
            << " tasks) ended, sbatch status " << status << "\n";
        std::vector<std::size_t> again;
        for (const std::size_t i : todo) {
            Outcome r;
            if (read_result(o.out_dir, task_name(m, m.tasks[i]), r) && r.attempt == attempts[i])
                continue;
            last_fault[i] =
                "Slurm task ended without a result (killed or failed; log " + o.out_dir + "/logs/)";
            again.push_back(i);
        }
        todo = again;
    }
}

} // namespace

namespace {

constexpr int kMaxShards = 4096;

// An item's options as the manifest gives them (an item, or a configuration of a product).
void read_trace_options(JsonObject& o, Item& it) {
    if (auto a = o.get("args"))
        for (const JsonNode& e : a->array(0, 64)) it.args.push_back(e.string());
    if (auto s = o.get("simd")) it.simd = s->string();
}

// "{name}" and "{scene}" in a product's expected-trace pattern.
std::string expand(std::string pattern, const std::string& name, const std::string& scene) {
    for (const auto& [key, value] : {std::pair<std::string, std::string>{"{name}", name},
                                     std::pair<std::string, std::string>{"{scene}", scene}})
        for (std::size_t at = pattern.find(key); at != std::string::npos;
             at = pattern.find(key, at + value.size()))
            pattern.replace(at, key.size(), value);
    return pattern;
}

// The items of one product: every scene × every configuration × every combination of the knob
// values, in that order (the last knob varying fastest).
void add_product(const JsonNode& n, const std::function<std::string(const JsonNode&)>& abs,
                 const fs::path& base, std::vector<Item>& items) {
    JsonObject o(n, {"scenes", "configs", "knobs", "expected", "shards"});
    std::vector<std::pair<std::string, std::string>> scenes; // stem, absolute path
    for (const JsonNode& e : o.at("scenes").array(1, kMaxItems))
        scenes.emplace_back(fs::path(e.string()).stem().string(), abs(e));
    std::vector<std::pair<std::string, Item>> configs; // name, its options
    if (auto c = o.get("configs")) {
        for (const JsonNode& e : c->array(1, 1000)) {
            JsonObject co(e, {"name", "args", "simd"});
            const JsonNode name = co.at("name");
            Item opts;
            read_trace_options(co, opts);
            co.finish();
            if (!is_item_name(name.string()))
                name.fail("a configuration name is 1 to 128 of A-Z a-z 0-9 _ . -");
            configs.emplace_back(name.string(), std::move(opts));
        }
    } else {
        configs.emplace_back("", Item{});
    }
    // knobs: {"KNOB": [V, …]}, each value checked as --set would check it.
    std::vector<std::vector<std::pair<std::string, std::string>>> axes; // per knob: (name, set)
    if (auto k = o.get("knobs")) {
        JsonObject ko(*k);
        for (const std::string& key : ko.keys()) {
            const JsonNode values = ko.at(key);
            const KnobInfo* knob = find_knob(key);
            if (!knob) values.fail("not a knob of `texsim config`");
            std::vector<std::pair<std::string, std::string>> axis;
            for (const JsonNode& v : values.array(1, 1000)) {
                const std::string text = v.raw().is_string()
                                             ? v.string()
                                             : std::to_string(v.integer(INT64_MIN, INT64_MAX));
                parse_knob_value(*knob, text, v.where());
                axis.emplace_back(key + "-" + text, key + "=" + text);
            }
            axes.push_back(std::move(axis));
        }
        ko.finish();
    }
    const JsonNode expected = o.at("expected");
    const std::string pattern = expected.string();
    int shards = 1;
    if (auto sh = o.get("shards")) shards = static_cast<int>(sh->integer(1, kMaxShards));
    o.finish();
    std::vector<std::size_t> at(axes.size(), 0);
    for (const auto& [stem, scene] : scenes)
        for (const auto& [config, opts] : configs)
            for (;;) {
                Item it = opts;
                it.name = stem + (config.empty() ? "" : "." + config);
                it.scene = scene;
                it.shards = shards;
                for (std::size_t k = 0; k < axes.size(); ++k) {
                    it.name += "." + axes[k][at[k]].first;
                    it.args.insert(it.args.end(), {"--set", axes[k][at[k]].second});
                }
                if (!is_item_name(it.name))
                    expected.fail("the generated item name '" + it.name +
                                  "' is not 1 to 128 of A-Z a-z 0-9 _ . -");
                it.expected = (base / expand(pattern, it.name, stem)).lexically_normal().string();
                items.push_back(std::move(it));
                std::size_t k = axes.size();
                while (k > 0 && ++at[k - 1] == axes[k - 1].size()) at[--k] = 0;
                if (k == 0) break;
            }
}

} // namespace

Manifest load_manifest(const std::string& path) {
    const nlohmann::json doc = read_json_file(path);
    Manifest m;
    m.file = fs::absolute(path).lexically_normal().string();
    const fs::path base = fs::path(m.file).parent_path();
    const std::function<std::string(const JsonNode&)> abs = [&](const JsonNode& n) {
        return (base / n.string()).lexically_normal().string();
    };
    JsonObject top(JsonNode(doc, path, ""), {"retries", "items", "products"});
    if (auto r = top.get("retries")) m.retries = static_cast<int>(r->integer(0, kMaxRetries));
    const std::optional<JsonNode> items = top.get("items");
    const std::optional<JsonNode> products = top.get("products");
    if (!items && !products) top.at("items"); // the error: neither items nor products
    if (items) {
        for (const JsonNode& n : items->array(1, kMaxItems)) {
            JsonObject o(n, {"name", "scene", "expected", "args", "simd", "shards"});
            Item it;
            const JsonNode name = o.at("name");
            it.name = name.string();
            if (!is_item_name(it.name)) name.fail("an item name is 1 to 128 of A-Z a-z 0-9 _ . -");
            for (const Item& other : m.items)
                if (other.name == it.name) name.fail("a second item with this name");
            it.scene = abs(o.at("scene"));
            it.expected = abs(o.at("expected"));
            read_trace_options(o, it);
            if (auto sh = o.get("shards")) it.shards = static_cast<int>(sh->integer(1, kMaxShards));
            o.finish();
            m.items.push_back(std::move(it));
        }
    }
    if (products)
        for (const JsonNode& n : products->array(1, 1000)) add_product(n, abs, base, m.items);
    top.finish();
    if (m.items.size() > kMaxItems)
        throw InputError(path, "the manifest has " + std::to_string(m.items.size()) +
                                   " items, more than " + std::to_string(kMaxItems));
    // Every task's files are named after it, so no two tasks may have one name.
    std::map<std::string, std::size_t> names;
    for (std::size_t i = 0; i < m.items.size(); ++i) {
        const Item& it = m.items[i];
        if (it.shards == 1)
            m.tasks.push_back({i, -1});
        else
            for (int b = 0; b < it.shards; ++b) m.tasks.push_back({i, b});
    }
    for (const Task& t : m.tasks)
        if (!names.emplace(task_name(m, t), t.item).second)
            throw InputError(path, "two items or bands are named '" + task_name(m, t) +
                                       "' (names must be unique; a sharded item's bands are "
                                       "NAME.band-K)");
    return m;
}

int run_task(const Manifest& m, std::size_t index, int attempt, const std::string& out_dir,
             std::ostream& err) {
    if (index >= m.tasks.size())
        throw InputError(m.file, "no task " + std::to_string(index) + " (the manifest has " +
                                     std::to_string(m.tasks.size()) + ")");
    const Task& task = m.tasks[index];
    const Item& it = m.items[task.item];
    const std::string name = task_name(m, task);
    const std::string trace = out_dir + "/traces/" + name + ".trace.zst";
    std::vector<std::string> argv{jobs::self_path()};
    if (!it.simd.empty()) argv.insert(argv.end(), {"--simd", it.simd});
    argv.insert(argv.end(), {"trace", it.scene, "-o", trace, "--quiet"});
    argv.insert(argv.end(), it.args.begin(), it.args.end());
    if (task.band >= 0)
        argv.insert(argv.end(),
                    {"--band", std::to_string(task.band) + "/" + std::to_string(it.shards)});
    const std::string trace_log = out_dir + "/logs/" + name + ".trace.log";
    const pid_t pid = jobs::spawn(argv, trace_log);
    if (pid < 0) throw InputError(argv[0], "cannot start: " + std::string(std::strerror(errno)));
    const int traced = jobs::wait_for(pid);

    Outcome r;
    r.attempt = attempt;
    std::ostringstream report;
    if (traced != 0) {
        r.status = "error";
        r.detail =
            "texsim trace exited with status " + std::to_string(traced) + " (" + trace_log + ")";
        if (traced > 128) return traced; // killed: no result, the collector retries
    } else if (task.band >= 0) {
        // A band is compared once every band is there and they are concatenated (run()).
        r.status = "traced";
        r.detail = "band " + std::to_string(task.band) + " of " + std::to_string(it.shards);
    } else {
        std::ostringstream diff_err;
        const int d = trace::diff_files(it.expected, trace, report, diff_err);
        r.status = d == 0 ? "pass" : d == 1 ? "fail" : "error";
        r.detail = d == 0   ? "traces equal"
                   : d == 1 ? "traces differ (diffs/" + it.name + ".txt)"
                            : diff_err.str();
    }
    const nlohmann::json j = {{"name", name},       {"status", r.status},
                              {"attempt", attempt}, {"detail", r.detail},
                              {"scene", it.scene},  {"expected", it.expected}};
    std::vector<OutputText> outputs{{result_path(out_dir, name), j.dump(2) + "\n"}};
    if (task.band < 0)
        outputs.insert(outputs.begin(), {out_dir + "/diffs/" + name + ".txt", report.str()});
    write_outputs(outputs);
    err << name << ": " << r.status << "\n";
    return 0;
}

namespace {

// The bands' traces of a sharded item, concatenated in order into its trace (byte for byte the
// one-process trace: the first band has the header, the last the trailer; zstd frames
// concatenated are one stream), then diffed like an item's; its result is published.
Outcome join_bands(const Manifest& m, std::size_t item, const std::vector<Outcome>& bands,
                   const std::string& dir) {
    const Item& it = m.items[item];
    Outcome r{"pass", 0, ""};
    for (const Outcome& b : bands) r.attempt = std::max(r.attempt, b.attempt);
    for (std::size_t k = 0; k < bands.size(); ++k)
        if (bands[k].status != "traced")
            return {"error", r.attempt,
                    "band " + std::to_string(k) + ": " + bands[k].status + ": " + bands[k].detail};
    const std::string trace = dir + "/traces/" + it.name + ".trace.zst";
    {
        PendingFile joined(trace);
        std::ofstream out(joined.tmp(), std::ios::binary | std::ios::trunc);
        for (int k = 0; k < it.shards; ++k) {
            const std::string part =
                dir + "/traces/" + it.name + ".band-" + std::to_string(k) + ".trace.zst";
            std::ifstream in(part, std::ios::binary);
            if (!in) throw InputError(part, "cannot read the band's trace");
            out << in.rdbuf();
        }
        out.close();
        if (!out) throw InputError(trace, "cannot write the joined trace");
        joined.publish();
    }
    std::ostringstream report, diff_err;
    const int d = trace::diff_files(it.expected, trace, report, diff_err);
    r.status = d == 0 ? "pass" : d == 1 ? "fail" : "error";
    r.detail = d == 0   ? "traces equal (" + std::to_string(it.shards) + " bands joined)"
               : d == 1 ? "traces differ (diffs/" + it.name + ".txt)"
                        : diff_err.str();
    const nlohmann::json j = {{"name", it.name},    {"status", r.status}, {"attempt", r.attempt},
                              {"detail", r.detail}, {"scene", it.scene},  {"expected", it.expected},
                              {"shards", it.shards}};
    write_outputs({{dir + "/diffs/" + it.name + ".txt", report.str()},
                   {result_path(dir, it.name), j.dump(2) + "\n"}});
    return r;
}

} // namespace

int run(const Manifest& m, const Options& o, std::ostream& out, std::ostream& err) {
    if (o.out_dir.empty()) throw InputError("--out", "empty folder name");
    for (const char* sub : {"", "/results", "/traces", "/diffs", "/logs"}) {
        std::error_code ec;
        fs::create_directories(o.out_dir + sub, ec);
        if (ec) throw InputError(o.out_dir + sub, "cannot create the folder: " + ec.message());
    }
    const std::string self = jobs::self_path();
    std::vector<bool> keep(m.items.size(), false);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < m.items.size(); ++i) {
        Outcome r;
        if (o.rerun_failed && read_result(o.out_dir, m.items[i].name, r) && r.status == "pass") {
            keep[i] = true;
            ++kept;
        }
    }
    std::vector<std::size_t> todo;
    for (std::size_t t = 0; t < m.tasks.size(); ++t) {
        if (keep[m.tasks[t].item]) continue;
        std::error_code ec; // an old result is not this run's
        fs::remove(result_path(o.out_dir, task_name(m, m.tasks[t])), ec);
        fs::remove(result_path(o.out_dir, m.items[m.tasks[t].item].name), ec);
        todo.push_back(t);
    }
    std::vector<int> attempts(m.tasks.size(), 0);
    std::vector<std::string> last_fault(m.tasks.size());
    if (o.slurm)
        run_slurm(m, o, todo, attempts, last_fault, self, err);
    else
        run_local(m, o, todo, attempts, last_fault, self);

    // One result per item: its published file, or the fault that ended its last attempt; a
    // sharded item's from its bands, joined.
    std::vector<std::vector<std::size_t>> tasks_of(m.items.size());
    for (std::size_t t = 0; t < m.tasks.size(); ++t) tasks_of[m.tasks[t].item].push_back(t);
    std::size_t passed = 0, failed = 0, errors = 0, retried = 0;
    std::ostringstream summary, cases;
    for (std::size_t i = 0; i < m.items.size(); ++i) {
        const Item& it = m.items[i];
        Outcome r;
        int most = 0;
        for (const std::size_t t : tasks_of[i]) most = std::max(most, attempts[t]);
        if (keep[i] || it.shards == 1) {
            if (!read_result(o.out_dir, it.name, r))
                r = {"error", attempts[tasks_of[i][0]], last_fault[tasks_of[i][0]]};
        } else {
            std::vector<Outcome> bands;
            for (const std::size_t t : tasks_of[i]) {
                Outcome b;
                if (!read_result(o.out_dir, task_name(m, m.tasks[t]), b))
                    b = {"error", attempts[t], last_fault[t]};
                bands.push_back(b);
            }
            r = join_bands(m, i, bands, o.out_dir);
        }
        if (most > 1) ++retried; // in this run (a kept result is not)
        (r.status == "pass" ? passed : r.status == "fail" ? failed : errors) += 1;
        summary << it.name << " " << r.status << " attempts " << r.attempt << ": " << r.detail
                << "\n";
        cases << "  <testcase classname=\"texsim.regress\" name=\"" << plot::xml_escape(it.name)
              << "\">";
        if (r.status == "fail")
            cases << "<failure message=\"" << plot::xml_escape(r.detail) << "\"/>";
        else if (r.status == "error")
            cases << "<error message=\"" << plot::xml_escape(r.detail) << "\"/>";
        cases << "</testcase>\n";
    }
    std::ostringstream totals;
    totals << m.items.size() << " items: " << passed << " passed, " << failed << " failed, "
           << errors << " errors; " << retried << " retried; " << kept
           << " kept from the previous run\n";
    std::ostringstream junit;
    junit << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"texsim regress "
          << plot::xml_escape(m.file) << "\" tests=\"" << m.items.size() << "\" failures=\""
          << failed << "\" errors=\"" << errors << "\">\n"
          << cases.str() << "</testsuite>\n";
    write_outputs({{o.out_dir + "/summary.txt", summary.str() + totals.str()},
                   {o.out_dir + "/junit.xml", junit.str()}});
    out << summary.str() << totals.str();
    return failed + errors == 0 ? 0 : 1;
}

} // namespace texsim::regress
