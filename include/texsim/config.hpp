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
      "filter diameter: vulkan = 1 x the major axis (rho_max), paper = 2 x (two texels/pixel)")    \
    X(lod_distance, "lod", "distance", 0, 0, 1, "", "z|exact",                                     \
      "eye distance in the diameter: z = the paper's D ~ Z, exact = D with a per-pixel term")      \
    X(address_subtexel_bits, "address", "subtexel_bits", 8, 1, 8, "bits", "",                      \
      "fraction bits of the bilinear weights alpha, beta (Vulkan subTexelPrecisionBits)")          \
    X(trilinear_guard_bits, "trilinear", "guard_bits", 4, 0, 8, "bits", "",                        \
      "extra fraction bits kept between the lerps before the one final rounding")                  \
    X(contour_frac_bits, "contour", "frac_bits", 12, 8, 16, "bits", "",                            \
      "fraction bits of (t - 0.5) in the shift-add datapath")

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
// Strict: unknown groups or keys, wrong types and out-of-range values throw InputError naming
// `file` and the JSON path (prefix + "persp.newton_steps").
HardwareConfig config_from_json(const nlohmann::json& j, const std::string& file,
                                const std::string& path_prefix);
HardwareConfig load_config_file(const std::string& path);

// A table of every knob: name, default, range, unit, description.
void print_knob_table(std::ostream& out);

} // namespace texsim
