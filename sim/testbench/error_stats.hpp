// Per-stage error statistics of the testbench (SPEC §6): max and mean error in LSBs, a
// histogram, the worst pixel with its inputs, and pass/fail against the SPEC §7 tolerances.
#pragma once

#include <array>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "unit/pipeline.hpp"

namespace texsim {

struct ErrorStat {
    std::string name;                              // "persp.u local", "trilinear e2e"
    std::string unit;                              // what one LSB is: "1/256 texel"
    std::optional<double> max_target, mean_target; // none: reported only
    std::size_t count = 0;
    double max = 0, sum = 0;
    // Bins: 0, ≤1/4, ≤1/2, ≤1, ≤2, ≤4, ≤16, >16 LSB.
    static constexpr std::array<double, 7> kBinEdges{0, 0.25, 0.5, 1, 2, 4, 16};
    std::array<std::size_t, 8> histogram{};
    std::optional<PixelResult> worst;

    void add(double lsb, const PixelResult& px);
    double mean() const { return count ? sum / double(count) : 0; }
    bool passed() const;
};

class ErrorStats {
public:
    explicit ErrorStats(const Pipeline& p);
    void add(const PixelResult& px);
    void merge(const ErrorStats& other); // for tiles rendered apart
    const std::vector<ErrorStat>& stats() const { return stats_; }
    const ErrorStat* find(const std::string& name) const;
    bool passed() const;
    void print(std::ostream& out) const;

private:
    void add_freeform(const PixelResult& px);

    std::vector<ErrorStat> stats_;
    std::vector<VolumeMapping> mappings_; // per scene object
    std::array<double, 3> vol_lsb_{};     // 1/LSB of U, V (angles) and of linear/radial values
    std::size_t lod_frac_lsb_ = 256;
    double contour_lsb_ = 4096;
    std::size_t volume_first_ = 0; // the volume path's stats (volume_trace.hpp), if it has any
    std::size_t chain_first_ = 0;  // a 2D chain's stats (texsim/chain.hpp), if the scene has one
};

// One-line description of a pixel's stage inputs and outputs, for the worst-pixel report.
std::string describe(const PixelResult& px);

} // namespace texsim
