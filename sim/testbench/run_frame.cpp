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
    // Two phases: a sink that fails to seal (the trace's last write on /dev/full, say) throws
    // before anything is published, and every temporary is removed by its owner.
    for (FrameSink* s : sinks) s->seal();
    for (FrameSink* s : sinks) s->publish();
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
