// Writes the ROMs of the RTL stages (rtl/) as $readmemh files, from the model's own tables
// through the C API, so that the C++ model stays their one source of truth (docs/rtl.md), and
// each stage's parameters as a Yosys command.
//
//   rtl_roms SCENE CONFIG|- DIR
// The knobs are the scene's, or CONFIG's ('-': none). Writes into DIR (which must exist):
//   perspective_seeds.hex  the perspective seed table, raw u1.persp.seed_bits
//   lod_log2.hex           the LOD's log2 table log2(1 + i/2^k), raw u1.lod.log2_frac_bits
//   contour_gamma.hex      the contour's linear γ' table 2^(k/256) − 1, raw u0.16 (empty with
//                          contour.gamma = log2_fraction: that stage has no ROM)
//   perspective.ys, lod.ys, persp_lod.ys, trilinear.ys, address.ys, contour.ys,
//   addr_filter.ys
//                          the Yosys `chparam` setting each design's parameters to the knobs
//                          (scripts/rtl_area.sh)
// One entry a line, entry i on line i, in hex. Exit 2 on bad input (the model's message), no
// partial output (docs/outputs.md).
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "testbench/pending_file.hpp"
#include "texsim/error.hpp"
#include "texsim/texsim.h"
#include "tools/rtl_parameters.hpp"

namespace {

// A table through one of the C API's (model, out, capacity, &count) calls, as $readmemh text.
template <class Get>
std::string hex_table(const texsim_model* model, Get get) {
    std::int32_t count = 0;
    get(model, nullptr, 0, &count);
    std::vector<std::uint64_t> entries(static_cast<std::size_t>(count));
    get(model, entries.data(), count, &count);
    std::string text;
    char line[32];
    for (std::uint64_t e : entries) {
        std::snprintf(line, sizeof line, "%llx\n", (unsigned long long)e);
        text += line;
    }
    return text;
}

// `chparam` of module `top`: each parameter of the tables (once) set to its knob's value.
std::string chparam(const texsim_model* model,
                    std::initializer_list<std::span<const texsim::rtl::KnobParameter>> tables,
                    const char* top) {
    std::string ys = "chparam";
    std::set<std::string> set;
    for (std::span<const texsim::rtl::KnobParameter> table : tables)
        for (const texsim::rtl::KnobParameter& p : table) {
            if (!set.insert(p.name).second) continue; // MUL_LATENCY of both stages
            std::int64_t v = 0;
            texsim_knob(model, p.knob, &v);
            ys += std::string(" -set ") + p.name + " " + std::to_string(v);
        }
    return ys + " " + top + "\n";
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: rtl_roms SCENE CONFIG|- DIR\n");
        return 2;
    }
    const std::string config = argv[2], dir = argv[3];
    texsim_model* model = nullptr;
    if (texsim_model_create(argv[1], config == "-" ? nullptr : config.c_str(), &model) !=
        TEXSIM_OK) {
        std::fprintf(stderr, "rtl_roms: %s\n", texsim_last_error());
        return 2;
    }
    const std::unique_ptr<texsim_model, void (*)(texsim_model*)> owner(model, texsim_model_destroy);
    const std::vector<texsim::OutputText> outputs{
        {dir + "/perspective_seeds.hex", hex_table(model, texsim_perspective_seeds)},
        {dir + "/lod_log2.hex", hex_table(model, texsim_lod_log2_table)},
        {dir + "/contour_gamma.hex", hex_table(model, texsim_contour_gamma_table)},
        {dir + "/perspective.ys",
         chparam(model, {texsim::rtl::kPerspectiveParameters}, "texsim_perspective")},
        {dir + "/lod.ys", chparam(model, {texsim::rtl::kLodParameters}, "texsim_lod")},
        {dir + "/trilinear.ys",
         chparam(model, {texsim::rtl::kTrilinearParameters}, "texsim_trilinear")},
        {dir + "/persp_lod.ys", chparam(model,
                                        {texsim::rtl::kPerspectiveParameters,
                                         texsim::rtl::kLodParameters, texsim::rtl::kFifoParameters},
                                        "texsim_persp_lod")},
        {dir + "/address.ys", chparam(model, {texsim::rtl::kAddressParameters}, "texsim_address")},
        {dir + "/contour.ys", chparam(model, {texsim::rtl::kContourParameters}, "texsim_contour")},
        {dir + "/addr_filter.ys",
         chparam(model,
                 {texsim::rtl::kAddressParameters, texsim::rtl::kTrilinearParameters,
                  texsim::rtl::kFifoParameters, texsim::rtl::kMemoryParameters},
                 "texsim_addr_filter")}};
    try {
        texsim::write_outputs(outputs);
    } catch (const texsim::InputError& e) {
        std::fprintf(stderr, "rtl_roms: %s\n", e.what());
        return 2;
    }
    return 0;
}
