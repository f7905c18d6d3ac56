// `texsim regress` run locally through the real process (docs/regression.md "Manifests"): the
// summary and JUnit XML of passing and differing items, --rerun-failed running only what did
// not pass, a task killed mid-run (SIGKILL) run again and counted once, and a bad manifest
// refused naming the file, the key and the value. tests/slurm_regress.sh does the same on Slurm.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "process_util.hpp"
#include "test_util.hpp"

using namespace texsim::testing;
namespace fs = std::filesystem;

namespace {

// A folder with the small scene, its trace and a second scene of another size with its trace.
struct Setup {
    TempDir dir;
    std::string scene = dir.write("a.json", kSmallScene);
    std::string other = dir.write("b.json", replaced_once(kSmallScene, "[16, 12]", "[20, 10]"));
    std::string expected_a = dir.file("a.trace"), expected_b = dir.file("b.trace");
    Setup() {
        REQUIRE(run_texsim({"trace", scene, "-o", expected_a, "--quiet"}).status == 0);
        REQUIRE(run_texsim({"trace", other, "-o", expected_b, "--quiet"}).status == 0);
    }
    std::string manifest(const std::string& items) const {
        return dir.write("manifest.json", "{\"retries\": 1, \"items\": [" + items + "]}");
    }
    static std::string item(const std::string& name, const std::string& scene,
                            const std::string& expected, const std::string& args = "") {
        return "{\"name\": \"" + name + "\", \"scene\": \"" + scene + "\", \"expected\": \"" +
               expected + "\", \"args\": [" + args + "]}";
    }
};

std::string line_of(const std::string& text, const std::string& start) {
    const auto p = text.find(start);
    if (p == std::string::npos) return "";
    return text.substr(p, text.find('\n', p) - p);
}

} // namespace

TEST_CASE("regress: passing and differing items, the summary, JUnit and --rerun-failed") {
    Setup s;
    // "wrong" expects the other scene's trace: a different frame, so its traces differ.
    // "packed" expects a compressed trace: expected traces are read plain or .zst alike.
    const std::string packed = s.dir.file("a.trace.zst");
    REQUIRE(run_texsim({"trace", s.scene, "-o", packed, "--quiet"}).status == 0);
    const std::string m = s.manifest(Setup::item("good", s.scene, s.expected_a) + "," +
                                     Setup::item("wrong", s.scene, s.expected_b) + "," +
                                     Setup::item("packed", s.scene, packed));
    const std::string out = s.dir.file("out");
    const ProcessResult r = run_texsim({"regress", m, "--out", out, "--jobs", "2"});
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    CHECK(r.status == 1);
    const std::string summary = read_all(out + "/summary.txt");
    CHECK(line_of(summary, "good ") == "good pass attempts 1: traces equal");
    CHECK(line_of(summary, "wrong ") == "wrong fail attempts 1: traces differ (diffs/wrong.txt)");
    CHECK(line_of(summary, "packed ") == "packed pass attempts 1: traces equal");
    CHECK(summary.find("3 items: 2 passed, 1 failed, 0 errors; 0 retried; 0 kept") !=
          std::string::npos);
    const std::string junit = read_all(out + "/junit.xml");
    CHECK(junit.find("tests=\"3\" failures=\"1\" errors=\"0\"") != std::string::npos);
    CHECK(junit.find("name=\"good\"></testcase>") != std::string::npos);
    CHECK(junit.find("name=\"wrong\"><failure") != std::string::npos);
    CHECK(read_all(out + "/diffs/wrong.txt").find("traces differ") != std::string::npos);
    // The trace of an item is kept compressed and equals the plain one.
    CHECK(run_texsim({"diff", out + "/traces/good.trace.zst", s.expected_a}).status == 0);

    // Fix the wrong item's expectation: only it runs again, the good one is kept.
    const auto good_time = fs::last_write_time(out + "/results/good.json");
    s.manifest(Setup::item("good", s.scene, s.expected_a) + "," +
               Setup::item("wrong", s.other, s.expected_b) + "," +
               Setup::item("packed", s.scene, packed));
    const ProcessResult again = run_texsim({"regress", m, "--out", out, "--rerun-failed"});
    INFO("stderr: " << again.err);
    CHECK(again.status == 0);
    const std::string summary2 = read_all(out + "/summary.txt");
    CHECK(summary2.find("3 items: 3 passed, 0 failed, 0 errors; 0 retried; 2 kept") !=
          std::string::npos);
    CHECK(fs::last_write_time(out + "/results/good.json") == good_time);
}

TEST_CASE("regress: a task killed mid-run is run again and its item counted once") {
    Setup s;
    // A frame large enough that its task is still running when it is killed.
    const std::string big = s.dir.file("big.trace");
    REQUIRE(
        run_texsim({"trace", s.scene, "-o", big, "--quiet", "--resolution", "640x480"}).status ==
        0);
    const std::string m =
        s.manifest(Setup::item("big", s.scene, big, "\"--resolution\", \"640x480\""));
    const std::string out = s.dir.file("out");
    TexsimProcess collector({"regress", m, "--out", out, "--jobs", "1"});
    // The collector's first task: its child, once the task has started its trace (the log).
    pid_t task = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (task == 0 && std::chrono::steady_clock::now() < end) {
        std::ifstream children("/proc/" + std::to_string(collector.pid()) + "/task/" +
                               std::to_string(collector.pid()) + "/children");
        long pid = 0;
        if (children >> pid && fs::exists(out + "/logs/big.trace.log")) task = pid_t(pid);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    REQUIRE(task > 0);
    REQUIRE(::kill(task, SIGKILL) == 0);
    const ProcessResult r = collector.wait();
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    CHECK(r.status == 0);
    const std::string summary = read_all(out + "/summary.txt");
    CHECK(line_of(summary, "big ") == "big pass attempts 2: traces equal");
    CHECK(summary.find("1 items: 1 passed, 0 failed, 0 errors; 1 retried") != std::string::npos);
}

TEST_CASE("regress: a sharded item's bands, joined, are the one-process trace") {
    Setup s;
    // 3 bands of a 12-row frame and 4 bands of a 2-row frame (rows 0:0, 0:1, 1:1, 1:2: two of
    // them empty), with the timing records: each joined trace must equal one process's trace.
    const std::string timed = s.dir.file("a.timed.trace"), flat = s.dir.file("a.flat.trace");
    REQUIRE(run_texsim({"trace", s.scene, "-o", timed, "--quiet", "--timing"}).status == 0);
    REQUIRE(
        run_texsim({"trace", s.scene, "-o", flat, "--quiet", "--timing", "--resolution", "16x2"})
            .status == 0);
    const std::string m = s.dir.write(
        "manifest.json", "{\"items\": [" +
                             replaced_once(Setup::item("three", s.scene, timed, "\"--timing\""),
                                           "}", ", \"shards\": 3}") +
                             "," +
                             replaced_once(Setup::item("flat", s.scene, flat,
                                                       "\"--timing\", \"--resolution\", \"16x2\""),
                                           "}", ", \"shards\": 4}") +
                             "]}");
    const std::string out = s.dir.file("out");
    const ProcessResult r = run_texsim({"regress", m, "--out", out, "--jobs", "2"});
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    CHECK(r.status == 0);
    const std::string summary = read_all(out + "/summary.txt");
    CHECK(line_of(summary, "three ") == "three pass attempts 1: traces equal (3 bands joined)");
    CHECK(line_of(summary, "flat ") == "flat pass attempts 1: traces equal (4 bands joined)");
    CHECK(summary.find("2 items: 2 passed, 0 failed, 0 errors") != std::string::npos);
    CHECK(fs::exists(out + "/results/three.band-2.json"));
    CHECK(fs::exists(out + "/traces/flat.band-3.trace.zst"));
    // The joined .zst holds the plain trace's bytes exactly (the real zstd decompresses it).
    const std::string plain = s.dir.file("joined.trace");
    REQUIRE(std::system(("zstd -q -d -c " + out + "/traces/three.trace.zst > " + plain).c_str()) ==
            0);
    CHECK(read_all(plain) == read_all(timed));
}

TEST_CASE("regress: a product of scenes, configurations and knob values") {
    Setup s;
    // Expected traces made one by one with the options each generated item must get.
    struct Want {
        std::string name, scene;
        std::vector<std::string> args;
    };
    std::vector<Want> want;
    for (const auto& [stem, scene] : {std::pair<std::string, std::string>{"a", s.scene},
                                      std::pair<std::string, std::string>{"b", s.other}})
        for (const auto& [config, args] :
             {std::pair<std::string, std::vector<std::string>>{"plain", {}},
              std::pair<std::string, std::vector<std::string>>{"timed", {"--timing"}}})
            for (const std::string latency : {"0", "40"}) {
                Want w{stem + "." + config + ".memory.latency-" + latency, scene, args};
                w.args.insert(w.args.end(), {"--set", "memory.latency=" + latency});
                want.push_back(w);
            }
    for (const Want& w : want) {
        std::vector<std::string> argv{"trace", w.scene, "-o", s.dir.file(w.name + ".trace"),
                                      "--quiet"};
        argv.insert(argv.end(), w.args.begin(), w.args.end());
        REQUIRE(run_texsim(argv).status == 0);
    }
    const std::string m = s.dir.write("manifest.json", R"({"products": [{
        "scenes": ["a.json", "b.json"],
        "configs": [{"name": "plain"}, {"name": "timed", "args": ["--timing"]}],
        "knobs": {"memory.latency": [0, 40]},
        "expected": "{name}.trace"}]})");
    const std::string out = s.dir.file("out");
    const ProcessResult r = run_texsim({"regress", m, "--out", out, "--jobs", "2"});
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    CHECK(r.status == 0);
    const std::string summary = read_all(out + "/summary.txt");
    for (const Want& w : want)
        CHECK(line_of(summary, w.name + " ") == w.name + " pass attempts 1: traces equal");
    CHECK(summary.find("8 items: 8 passed, 0 failed, 0 errors") != std::string::npos);
    // The timing records do move with the latency: the product's items are not all one trace.
    CHECK(read_all(s.dir.file("a.timed.memory.latency-0.trace")) !=
          read_all(s.dir.file("a.timed.memory.latency-40.trace")));
}

TEST_CASE("regress: a bad manifest names the file, the key and the value, exit 2") {
    Setup s;
    const auto expect = [&](const std::string& items, const std::string& what) {
        const std::string m = s.manifest(items);
        const ProcessResult r = run_texsim({"regress", m, "--out", s.dir.file("o")});
        INFO("stderr: " << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find(m) != std::string::npos);
        CHECK(r.err.find(what) != std::string::npos);
    };
    expect(Setup::item("a b", s.scene, s.expected_a), "items[0].name");
    expect(Setup::item("x", s.scene, s.expected_a) + "," + Setup::item("x", s.scene, s.expected_a),
           "a second item with this name");
    expect("{\"name\": \"x\", \"scene\": \"a.json\", \"expectd\": \"a.trace\"}", "expectd");
    expect("", "items");
    const auto product = [&](const std::string& body, const std::string& what) {
        const std::string m = s.dir.write("manifest.json", "{\"products\": [" + body + "]}");
        const ProcessResult r = run_texsim({"regress", m, "--out", s.dir.file("o")});
        INFO("stderr: " << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.find(m) != std::string::npos);
        CHECK(r.err.find(what) != std::string::npos);
    };
    product(R"({"scenes": ["a.json"], "knobs": {"memory.latncy": [0]}, "expected": "x"})",
            "products[0].knobs.memory.latncy");
    product(R"({"scenes": ["a.json"], "knobs": {"memory.latency": [-3]}, "expected": "x"})", "-3");
    product(R"({"scenes": ["a.json"], "expected": "x", "shards": 0})", "products[0].shards");
    product(R"({"scenes": ["a.json"], "configs": [{"name": "a b"}], "expected": "x"})",
            "products[0].configs[0].name");
}
