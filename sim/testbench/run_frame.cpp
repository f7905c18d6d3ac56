#include <chrono>
#include <filesystem>
#include <ostream>
#include <unistd.h>

#include "testbench/testbench.hpp"
#include "texsim/error.hpp"

namespace texsim {

void run_frame(const Pipeline& p, const std::vector<FrameSink*>& sinks, std::ostream* progress) {
    const int w = p.scene().camera.width, h = p.scene().camera.height;
    const auto start = std::chrono::steady_clock::now();
    auto last = start;
    bool shown = false;
    for (int y = 0; y < h; ++y) {
        std::vector<PerspectiveNumerators> rows = p.start_row(0, y);
        for (int x = 0; x < w; ++x) {
            const PixelResult px = p.evaluate(x, y, rows);
            for (FrameSink* s : sinks) s->pixel(px);
            p.step_row(rows);
        }
        for (FrameSink* s : sinks) s->end_row(y);
        if (progress) {
            const auto now = std::chrono::steady_clock::now();
            if (now - start > std::chrono::seconds(1) &&
                now - last > std::chrono::milliseconds(250)) {
                *progress << "\rrendering: row " << (y + 1) << "/" << h << " ("
                          << (100 * (y + 1) / h) << "%)" << std::flush;
                last = now;
                shown = true;
            }
        }
    }
    if (shown) *progress << "\rrendering: row " << h << "/" << h << " (100%)\n" << std::flush;
    // Last sink first: the CLI adds the trace (which can still fail at its commit, e.g. on
    // /dev/full) after the EXR, whose temporary is then removed instead of published.
    for (auto s = sinks.rbegin(); s != sinks.rend(); ++s) (*s)->finish();
}

void check_writable(const std::string& path, bool regular_only) {
    namespace fs = std::filesystem;
    const fs::path p(path);
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(path, "output folder does not exist");
    if (fs::is_directory(p, ec)) throw InputError(path, "output path is a folder");
    if (regular_only && fs::exists(p, ec) && !fs::is_regular_file(p, ec))
        throw InputError(path, "output path exists and is not a regular file");
    if (::access(dir.c_str(), W_OK) != 0) throw InputError(path, "output folder is not writable");
    if (fs::exists(p, ec) && ::access(p.c_str(), W_OK) != 0)
        throw InputError(path, "output file is not writable");
}

} // namespace texsim
