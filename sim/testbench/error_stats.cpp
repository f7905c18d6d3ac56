#include "testbench/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace texsim {

namespace {

enum StatIndex {
    kPerspU,
    kPerspV,
    kLodLocal,
    kTriLocal,
    kContourLocal,
    kPerspUE2E,
    kPerspVE2E,
    kLodE2E,
    kTriE2E,
    kContourDivision,
    kFinalE2E,
    kStatCount
};

double color_error(const Rgba8& c, const std::array<double, 4>& g) {
    double e = 0;
    for (int k = 0; k < 4; ++k) e = std::max(e, std::fabs(double(c[k]) - g[k]));
    return e;
}

} // namespace

void ErrorStat::add(double lsb, const PixelResult& px) {
    ++count;
    sum += lsb;
    std::size_t bin = 0;
    while (bin < kBinEdges.size() && lsb > kBinEdges[bin]) ++bin;
    ++histogram[bin];
    if (!worst || lsb > max) {
        max = lsb;
        worst = px;
    }
}

bool ErrorStat::passed() const {
    if (max_target && max > *max_target) return false;
    if (mean_target && mean() > *mean_target) return false;
    return true;
}

ErrorStats::ErrorStats(const Pipeline& p) {
    const HardwareConfig& c = p.scene().hardware;
    lod_frac_lsb_ = std::size_t(1) << Lambda::frac_bits;
    contour_lsb_ = std::ldexp(1.0, int(c.contour_frac_bits));
    stats_.resize(kStatCount);
    auto set = [&](int i, std::string name, std::string unit, std::optional<double> max,
                   std::optional<double> mean) {
        stats_[i].name = std::move(name);
        stats_[i].unit = std::move(unit);
        stats_[i].max_target = max;
        stats_[i].mean_target = mean;
    };
    // SPEC §7 targets.
    set(kPerspU, "persp.u local", "1/256 texel (s16.8)", 1.0, std::nullopt);
    set(kPerspV, "persp.v local", "1/256 texel (s16.8)", 1.0, std::nullopt);
    set(kLodLocal, "lod.lambda local", "1/256 level (s5.8)", 1.0, std::nullopt);
    set(kTriLocal, "trilinear local", "8-bit LSB", 1.0, std::nullopt);
    set(kContourLocal, "contour.T local", "2^-contour.frac_bits", 1.0, std::nullopt);
    set(kPerspUE2E, "persp.u e2e", "1/256 texel (s16.8)", std::nullopt, std::nullopt);
    set(kPerspVE2E, "persp.v e2e", "1/256 texel (s16.8)", std::nullopt, std::nullopt);
    set(kLodE2E, "lod.lambda e2e", "1/256 level (s5.8)", std::nullopt, std::nullopt);
    set(kTriE2E, "trilinear e2e", "8-bit LSB", 2.0, 0.5);
    set(kContourDivision, "contour.T vs division", "2^-contour.frac_bits", std::nullopt,
        std::nullopt);
    set(kFinalE2E, "final colour e2e", "8-bit LSB", std::nullopt, std::nullopt);
}

void ErrorStats::add(const PixelResult& px) {
    if (px.object < 0) return;
    const PerspectiveOut& p = px.persp;
    const double lsb_uv = 256.0;
    // Stage-local perspective: valid, unsaturated pixels (saturation is flagged, by design).
    if (!(p.flags & kSaturatedU))
        stats_[kPerspU].add(std::fabs(p.u.to_double() - px.persp_local.u) * lsb_uv, px);
    if (!(p.flags & kSaturatedV))
        stats_[kPerspV].add(std::fabs(p.v.to_double() - px.persp_local.v) * lsb_uv, px);
    if (!(p.flags & kSaturatedU))
        stats_[kPerspUE2E].add(std::fabs(p.u.to_double() - px.persp_e2e.u) * lsb_uv, px);
    if (!(p.flags & kSaturatedV))
        stats_[kPerspVE2E].add(std::fabs(p.v.to_double() - px.persp_e2e.v) * lsb_uv, px);

    auto add_sample = [&](const SampleResult& s) {
        const double l = double(lod_frac_lsb_);
        stats_[kLodLocal].add(std::fabs(s.lod.lambda.to_double() - s.lambda_local) * l, px);
        stats_[kLodE2E].add(std::fabs(s.lod.lambda.to_double() - s.lambda_e2e) * l, px);
        stats_[kTriLocal].add(color_error(s.tri.color, s.color_local), px);
        stats_[kTriE2E].add(color_error(s.tri.color, s.color_e2e), px);
    };
    if (px.texture) add_sample(*px.texture);
    if (px.contour) {
        const ContourResult& c = *px.contour;
        add_sample(c.shape);
        if (c.inside_textured) add_sample(c.inside);
        if (c.outside_textured) add_sample(c.outside);
        const double t = c.out.t.to_double();
        stats_[kContourLocal].add(std::fabs(t - c.t_local) * contour_lsb_, px);
        stats_[kContourDivision].add(std::fabs(t - c.t_exact) * contour_lsb_, px);
    }
    stats_[kFinalE2E].add(color_error(px.color, px.color_e2e), px);
}

void ErrorStats::merge(const ErrorStats& other) {
    for (std::size_t i = 0; i < stats_.size(); ++i) {
        ErrorStat& a = stats_[i];
        const ErrorStat& b = other.stats_[i];
        if (b.count == 0) continue;
        if (!a.worst || (b.worst && b.max > a.max)) {
            a.max = b.max;
            a.worst = b.worst;
        }
        a.count += b.count;
        a.sum += b.sum;
        for (std::size_t k = 0; k < a.histogram.size(); ++k) a.histogram[k] += b.histogram[k];
    }
}

const ErrorStat* ErrorStats::find(const std::string& name) const {
    for (const auto& s : stats_)
        if (s.name == name) return &s;
    return nullptr;
}

bool ErrorStats::passed() const {
    return std::all_of(stats_.begin(), stats_.end(), [](const ErrorStat& s) { return s.passed(); });
}

std::string describe(const PixelResult& px) {
    std::ostringstream s;
    s << "pixel (" << px.x << ", " << px.y << ") object " << px.object;
    if (px.object < 0) return s.str();
    const PerspectiveOut& p = px.persp;
    s << std::setprecision(10) << ": u " << p.u.to_double() << " (golden " << px.persp_local.u
      << ", exact " << px.persp_e2e.u << "), v " << p.v.to_double() << " (golden "
      << px.persp_local.v << ", exact " << px.persp_e2e.v << "), W " << p.w_mant.to_double()
      << "*2^" << p.w_exp << ", flags " << int(p.flags);
    const SampleResult* t = px.texture ? &*px.texture : px.contour ? &px.contour->shape : nullptr;
    if (t) {
        s << "; lambda " << t->lod.lambda.to_double() << " (golden " << t->lambda_local << ", e2e "
          << t->lambda_e2e << "), levels " << int(t->lod.fine) << "/" << int(t->lod.coarse)
          << " gamma " << t->lod.gamma.to_double() << "; rgba " << int(t->tri.color[0]) << ","
          << int(t->tri.color[1]) << "," << int(t->tri.color[2]) << "," << int(t->tri.color[3])
          << " (golden " << t->color_local[0] << "," << t->color_local[1] << ","
          << t->color_local[2] << "," << t->color_local[3] << ")";
    }
    return s.str();
}

void ErrorStats::print(std::ostream& out) const {
    out << std::left << std::setw(24) << "stage" << std::right << std::setw(10) << "pixels"
        << std::setw(10) << "max" << std::setw(10) << "mean" << std::setw(12) << "target"
        << "  verdict  histogram (0 | .25 | .5 | 1 | 2 | 4 | 16 | more)\n";
    for (const auto& s : stats_) {
        if (s.count == 0) continue;
        std::ostringstream target;
        if (s.max_target) target << "<=" << *s.max_target;
        if (s.mean_target) target << " m<=" << *s.mean_target;
        out << std::left << std::setw(24) << s.name << std::right << std::setw(10) << s.count
            << std::fixed << std::setprecision(3) << std::setw(10) << s.max << std::setw(10)
            << s.mean() << std::defaultfloat << std::setw(12) << target.str() << "  " << std::left
            << std::setw(7)
            << (s.max_target || s.mean_target ? (s.passed() ? "pass" : "FAIL") : "report")
            << std::right << "  ";
        for (std::size_t k = 0; k < s.histogram.size(); ++k)
            out << (k ? " " : "") << s.histogram[k];
        out << "\n";
    }
    for (const auto& s : stats_) {
        if (s.count == 0 || !s.worst || s.max == 0) continue;
        out << "worst " << s.name << " (" << s.max << " LSB of " << s.unit
            << "): " << describe(*s.worst) << "\n";
    }
}

} // namespace texsim
