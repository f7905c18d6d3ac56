// Writes the ROMs of the RTL stages (rtl/) as $readmemh files, from the model's own tables
// through the C API, so that the C++ model stays their one source of truth (docs/rtl.md).
//
//   rtl_roms SCENE CONFIG|- PERSPECTIVE_SEEDS.hex [PARAMETERS.ys]
// The knobs are the scene's, or CONFIG's ('-': none). The perspective seed table: one entry a
// line, entry i on line i, in hex, raw u1.persp.seed_bits. PARAMETERS.ys: the Yosys command
// that sets the stage's parameters to those knobs (scripts/rtl_area.sh). Exit 2 on bad input
// (the model's message), no partial output (docs/outputs.md).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "testbench/pending_file.hpp"
#include "texsim/error.hpp"
#include "texsim/texsim.h"

int main(int argc, char** argv) {
    if (argc != 4 && argc != 5) {
        std::fprintf(stderr, "usage: rtl_roms SCENE CONFIG|- PERSPECTIVE_SEEDS.hex "
                             "[PARAMETERS.ys]\n");
        return 2;
    }
    const std::string config = argv[2];
    texsim_model* model = nullptr;
    if (texsim_model_create(argv[1], config == "-" ? nullptr : config.c_str(), &model) !=
        TEXSIM_OK) {
        std::fprintf(stderr, "rtl_roms: %s\n", texsim_last_error());
        return 2;
    }
    const std::unique_ptr<texsim_model, void (*)(texsim_model*)> owner(model, texsim_model_destroy);
    std::int32_t count = 0;
    texsim_perspective_seeds(model, nullptr, 0, &count);
    std::vector<std::uint64_t> seeds(static_cast<std::size_t>(count));
    texsim_perspective_seeds(model, seeds.data(), count, &count);
    std::string text;
    char line[32];
    for (std::uint64_t s : seeds) {
        std::snprintf(line, sizeof line, "%llx\n", (unsigned long long)s);
        text += line;
    }
    std::vector<texsim::OutputText> outputs{{argv[3], text}};
    if (argc == 5) {
        // The perspective stage's parameters and the knobs they stand for (rtl/perspective).
        const char* const parameters[][2] = {{"COEF_BITS", "persp.coef_bits"},
                                             {"SEED_INDEX_BITS", "persp.seed_index_bits"},
                                             {"SEED_BITS", "persp.seed_bits"},
                                             {"NEWTON_STEPS", "persp.newton_steps"},
                                             {"RECIP_FRAC_BITS", "persp.recip_frac_bits"},
                                             {"UV_FRAC_BITS", "persp.uv_frac_bits"},
                                             {"MUL_LATENCY", "timing.mul_latency"}};
        std::string ys = "chparam";
        for (const auto& p : parameters) {
            std::int64_t v = 0;
            texsim_knob(model, p[1], &v);
            ys += std::string(" -set ") + p[0] + " " + std::to_string(v);
        }
        outputs.push_back({argv[4], ys + " texsim_perspective\n"});
    }
    try {
        texsim::write_outputs(outputs);
    } catch (const texsim::InputError& e) {
        std::fprintf(stderr, "rtl_roms: %s\n", e.what());
        return 2;
    }
    return 0;
}
