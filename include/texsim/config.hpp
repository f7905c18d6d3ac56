// The hardware configuration: every knob of the texture unit, declared once with its unit,
// default and allowed range (SPEC §4: every width, table size and iteration count is a knob).
//
// A knob is an integer; knobs with `choices` take one of the named strings in JSON and hold
// its index. In JSON the configuration nests by group: {"persp": {"newton_steps": 2}}.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace texsim {

// X(member, group, key, default, min, max, unit, choices, doc)
// `choices` is "" for plain integers, else the names of the values 0, 1, … separated by '|'.
#define TEXSIM_KNOBS(X)                                                                            \
    X(persp_coef_bits, "persp", "coef_bits", 32, 12, 48, "bits", "",                               \
      "significant bits of each plane coefficient (block floating point: one exponent per row)")   \
    X(persp_seed_index_bits, "persp", "seed_index_bits", 7, 1, 12, "bits", "",                     \
      "reciprocal seed table has 2^k entries, indexed by the k bits after W's leading one")        \
    X(persp_seed_bits, "persp", "seed_bits", 10, 4, 24, "bits", "",                                \
      "fraction bits of each reciprocal seed entry")                                               \
    X(persp_newton_steps, "persp", "newton_steps", 2, 0, 4, "steps", "",                           \
      "Newton-Raphson steps refining the reciprocal seed")                                         \
    X(persp_recip_frac_bits, "persp", "recip_frac_bits", 32, 8, 40, "bits", "",                    \
      "fraction bits of the normalised reciprocal and of each Newton-Raphson step")                \
    X(persp_uv_frac_bits, "persp", "uv_frac_bits", 8, 1, 8, "bits", "",                            \
      "fraction bits of u, v kept in their s16.8 container")                                       \
    X(lod_log2_table_bits, "lod", "log2_table_bits", 6, 1, 10, "bits", "",                         \
      "log2 mantissa table has 2^k entries")                                                       \
    X(lod_log2_interpolate, "lod", "log2_interpolate", 1, 0, 1, "bool", "",                        \
      "interpolate linearly between log2 table entries")                                           \
    X(lod_log2_frac_bits, "lod", "log2_frac_bits", 12, 4, 16, "bits", "",                          \
      "fraction bits of log2 table entries and of the internal log2(W)")                           \
    X(lod_lambda_frac_bits, "lod", "lambda_frac_bits", 8, 1, 8, "bits", "",                        \
      "fraction bits of lambda kept in its s5.8 container (gamma has as many)")                    \
    X(lod_footprint, "lod", "footprint", 1, 0, 1, "", "vulkan|paper",                              \
      "factor F of the paper's isotropic diameter, lambda = log2(F s Z^2 / (f d)): vulkan = F 1 "  \
      "(not rho_max: 0.12 level below it on average, 0.34 at most; texsim verify), paper = F 2 "   \
      "(one level above vulkan)")                                                                  \
    X(lod_distance, "lod", "distance", 0, 0, 1, "", "z|exact",                                     \
      "eye distance in the diameter: z = the paper's D ~ Z, exact = D with a per-pixel term")      \
    X(address_subtexel_bits, "address", "subtexel_bits", 8, 1, 8, "bits", "",                      \
      "fraction bits of the bilinear weights alpha, beta (Vulkan subTexelPrecisionBits)")          \
    X(address_layout, "address", "layout", 2, 0, 2, "", "row_major|tiled|mip_pair",                \
      "texture memory layout the texel addresses follow, for the fetch and the cache model "      \
      "(mip_pair: the paper's Fig. 3 address from fu, fv, cu, cv)")                                \
    X(trilinear_guard_bits, "trilinear", "guard_bits", 4, 0, 8, "bits", "",                        \
      "extra fraction bits kept between the lerps before the one final rounding")                  \
    X(contour_frac_bits, "contour", "frac_bits", 12, 8, 16, "bits", "",                            \
      "fraction bits of (t - 0.5) in the shift-add datapath")                                      \
    X(contour_rule, "contour", "rule", 0, 0, 1, "", "paper|footprint",                             \
      "lambda the contour stage sharpens by: paper = the paper's lambda (of 2 delta D^2/d), "      \
      "sharpening only where it is < 0; footprint = lambda - 1 (Ps one texel per pixel, also "     \
      "sharpens where the paper's lambda is in [0, 1))")                                           \
    X(contour_gamma, "contour", "gamma", 0, 0, 1, "", "log2_fraction|linear",                      \
      "gamma' of the shift-add: log2_fraction = frac(-log2 Ps) (1 + gamma' ~ 2^gamma', up to "     \
      "6.15% off), linear = the mantissa of 1/Ps, 2^frac - 1 from a 2^8-entry table (exact "       \
      "up to its 16 bits)")                                                                        \
    X(volume_cordic_iterations, "volume", "cordic_iterations", 16, 4, 30, "iterations", "",        \
      "CORDIC iterations of the atan2 in the cylindrical and spherical mappings")                  \
    X(volume_angle_frac_bits, "volume", "angle_frac_bits", 16, 8, 24, "bits", "",                  \
      "fraction bits of angles in turns (U, V of the angular mappings)")                           \
    X(volume_coord_frac_bits, "volume", "coord_frac_bits", 16, 8, 24, "bits", "",                  \
      "fraction bits of object coordinates X, Y, Z and of the mapped U, V, W")                     \
    X(timing_mul_latency, "timing", "mul_latency", 3, 1, 16, "cycles", "",                         \
      "latency of one multiplier stage (Newton-Raphson steps, interpolations)")                    \
    X(timing_cordic_per_cycle, "timing", "cordic_per_cycle", 2, 1, 32, "iterations", "",           \
      "CORDIC micro-rotations the mapping unit's iterative CORDIC does per cycle (it is busy "     \
      "ceil(volume.cordic_iterations / this) cycles per angle)")                                   \
    X(timing_sqrt_per_cycle, "timing", "sqrt_per_cycle", 4, 1, 32, "digits", "",                   \
      "result bits the mapping unit's digit-recurrence square root makes per cycle (busy "         \
      "ceil(30 / this) cycles per root)")                                                          \
    X(timing_address_latency, "timing", "address_latency", 2, 1, 16, "cycles", "",                 \
      "latency of the address stage (wrap, split, layout)")                                        \
    X(timing_filter_latency, "timing", "filter_latency", 4, 1, 16, "cycles", "",                   \
      "latency of one bilinear filter pass")                                                       \
    X(timing_bilinear_units, "timing", "bilinear_units", 1, 1, 2, "units", "",                     \
      "bilinear filter units: 1 makes trilinear half rate, 2 full rate")                           \
    X(timing_fifo_depth, "timing", "fifo_depth", 4, 1, 256, "entries", "",                         \
      "depth of the FIFO between two pipeline stages")                                             \
    X(timing_fragment_fifo, "timing", "fragment_fifo", 256, 1, 4096, "entries", "",                \
      "fragment FIFO / reorder buffer: pixels in flight while texel misses are outstanding")       \
    X(timing_raster, "timing", "raster", 0, 0, 1, "", "scanline|tiled",                            \
      "order in which pixels enter the unit")                                                      \
    X(timing_tile_size, "timing", "tile_size", 8, 2, 64, "pixels", "",                             \
      "side of a raster tile (timing.raster = tiled)")                                             \
    X(cache_size_kib, "cache", "size_kib", 16, 1, 1024, "KiB", "", "texel cache capacity")         \
    X(cache_ways, "cache", "ways", 4, 1, 64, "ways", "", "texel cache associativity (LRU)")        \
    X(cache_line_bytes, "cache", "line_bytes", 64, 16, 1024, "bytes", "", "texel cache line size") \
    X(cache_ports, "cache", "ports", 4, 1, 16, "lines/cycle", "",                                  \
      "cache lines the texel cache can look up per cycle (banks)")                                 \
    X(memory_latency, "memory", "latency", 200, 0, 10000, "cycles", "",                            \
      "cycles from a cache miss's request to its line arriving")                                   \
    X(memory_bytes_per_cycle, "memory", "bytes_per_cycle", 16, 1, 1024, "bytes/cycle", "",         \
      "memory bandwidth")                                                                          \
    X(memory_max_outstanding, "memory", "max_outstanding", 32, 1, 1024, "misses", "",              \
      "cache misses in flight at once")

struct HardwareConfig {
#define TEXSIM_KNOB_MEMBER(member, group, key, def, lo, hi, unit, choices, doc)                    \
    std::int64_t member = def;
    TEXSIM_KNOBS(TEXSIM_KNOB_MEMBER)
#undef TEXSIM_KNOB_MEMBER

    bool operator==(const HardwareConfig&) const = default;
};

// The declaration of one knob, for listing, loading and sweeping.
struct KnobInfo {
    std::int64_t HardwareConfig::*member;
    std::string_view group, key; // JSON path group.key
    std::int64_t def, min, max;
    std::string_view unit, choices, doc;

    std::string name() const; // "persp.newton_steps"
    std::vector<std::string> choice_names() const;
    std::string value_name(std::int64_t v) const; // "2", or the choice's name
};

const std::vector<KnobInfo>& knobs();
const KnobInfo* find_knob(std::string_view name); // by "group.key"; nullptr if unknown

// Parses a knob value as written on a command line ("7", "exact"); throws InputError naming
// `where` on a bad value.
std::int64_t parse_knob_value(const KnobInfo& k, std::string_view text, const std::string& where);

// FNV-1a over "name=value\n" of every knob in declaration order: names the configuration in
// trace headers.
std::uint64_t config_hash(const HardwareConfig& c);
std::string hash_hex(std::uint64_t h); // 16 lowercase hex digits

nlohmann::json to_json(const HardwareConfig& c);
// The rules between knobs, which their ranges alone do not ensure: the texel cache holds at
// least as many lines (cache.size_kib · 1024 / cache.line_bytes) as it has ways. InputError
// naming `where` otherwise. Every configuration read from JSON is checked.
void check_config_consistency(const HardwareConfig& c, const std::string& where);
// Strict: unknown groups or keys, wrong types and out-of-range values throw InputError naming
// `file` and the JSON path (prefix + "persp.newton_steps"), and so does a configuration that
// breaks a rule of check_config_consistency (naming prefix + "cache.ways").
HardwareConfig config_from_json(const nlohmann::json& j, const std::string& file,
                                const std::string& path_prefix);
HardwareConfig load_config_file(const std::string& path);

// A table of every knob: name, default, range, unit, description.
void print_knob_table(std::ostream& out);
// The same as a Markdown table (docs/configuration.md holds it verbatim).
void print_knob_markdown(std::ostream& out);

} // namespace texsim
