// The conformance verifier (docs/verifier.md): every pixel's stage outputs checked against the
// set of results a graphics API's precision rules allow (rules.hpp), derived from the exact
// plane the end-to-end goldens use (perspective_golden_exact and its derivatives) and the
// precisions a Profile states. Per stage: pixels checked, pixels outside, the worst pixel with
// its allowed range; and the λ offset of the LOD formula from ρ_max.
#pragma once

#include <array>
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "testbench/testbench.hpp"
#include "unit/pipeline.hpp"
#include "verify/rules.hpp"

namespace texsim::verify {

// The stages checked, in pipeline order.
enum class Stage {
    Perspective, // u, v handed to the address stage, against the exact coordinates
    Lod,         // λ after bias and clamps, against the scale-factor bounds
    Level,       // the level(s) and the weight δ between them, against the allowed λ
    Address,     // per level: wrapped texel indices and α, β against the coordinate bounds
    Filter,      // the blend of the unit's own texels and weights (weights ± their precision)
    Final,       // the colour against everything the exact plane allows (end to end)
};
constexpr std::size_t kStages = 6;
const char* stage_name(Stage s);
// What the stage's margins are measured in: "texel", "level", "8-bit LSB".
const char* stage_unit(Stage s);

struct Worst {
    int x = 0, y = 0;
    double value = 0;  // the unit's output (the worst channel or axis)
    Interval allowed;  // its allowed range
    double margin = 0; // distance inside the range (negative: outside by that much)
    std::string what;  // which value: "u", "v", "lambda", "level 2 u", "G"…
};

struct StageResult {
    std::size_t checked = 0, outside = 0; // pixels
    std::optional<Worst> worst;           // the smallest margin seen
};

// λ − (bias + footprint levels) − log2 ρ_max over the pixels whose λ no clamp touched.
struct LambdaOffset {
    std::size_t count = 0;
    double sum = 0, min = 0, max = 0;
    double mean() const { return count ? sum / double(count) : 0; }
};

struct Report {
    std::string profile;
    std::array<StageResult, kStages> stages;
    std::size_t pixels = 0;     // every pixel of the frame
    std::size_t checked = 0;    // pixels with at least one stage checked
    std::size_t conforming = 0; // of those, pixels with no stage outside
    std::size_t background = 0, untextured = 0;
    std::size_t free_form = 0; // not checked: coordinates from the mapping unit
    // Not checked: the texture's coordinates moved by a 2D chain (stage_chain.md), which no
    // API rule derives from the plane; its links' lookups are checked as any other.
    std::size_t chained = 0;
    std::size_t contour = 0;      // lookups checked, final colour not (the contour blend)
    std::size_t out_of_range = 0; // lookups skipped: exact coordinate beyond s16.8 or saturated
    std::size_t no_exact = 0;     // lookups skipped: the exact ray misses the plane
    std::size_t unchecked = 0;    // textured pixels whose every lookup was skipped
    LambdaOffset lambda_offset;
    // Fraction of the checked pixels inside on every stage (1 when none was checked).
    double fraction_conforming() const {
        return checked ? double(conforming) / double(checked) : 1.0;
    }
    bool conforms() const { return conforming == checked; }
};

class Verifier {
public:
    Verifier(const Pipeline& pipeline, Profile profile);
    // One pixel's results as the pipeline gave them, or with a value planted by a test.
    void add(const PixelResult& px);
    const Report& report() const { return report_; }

private:
    struct PixelChecks;
    void check_lookup(const BoundTexture& t, const SampleResult& r, const PixelResult& px,
                      bool first, PixelChecks& c);
    ColourRange allowed_level(const BoundTexture& t, double u, double v, int level) const;
    const Pipeline& pipeline_;
    Profile profile_;
    double footprint_levels_ = 0; // lod.footprint = paper: the diameter 2× is a +1 bias
    // Per texture and level: each channel's min and max (the bound of a wide candidate box).
    std::vector<std::vector<ColourRange>> level_ranges_;
    Report report_;
};

// Feeds a Verifier from run_frame.
class VerifySink : public FrameSink {
public:
    VerifySink(const Pipeline& p, Profile profile) : verifier(p, std::move(profile)) {}
    void pixel(const PixelResult& px) override { verifier.add(px); }
    Verifier verifier;
};

// The readable report and its JSON form (docs/verifier.md).
void print_report(std::ostream& out, const Report& r);
void print_json(std::ostream& out, const std::vector<Report>& reports, const std::string& scene);

} // namespace texsim::verify
