#include "testbench/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "testbench/volume_trace.hpp"
#include "unit/freeform.hpp"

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
    kVolULocal,
    kVolVLocal,
    kVolWLocal,
    kVolUE2E,
    kVolVE2E,
    kSurfLodStudy,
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

namespace {

// A 2D chain's stats, from chain_first_.
enum ChainStat : std::size_t {
    kChainDuLocal,
    kChainDvLocal,
    kChainDuE2E,
    kChainDvE2E,
    kChainedTriE2E,
    kChainStats
};

} // namespace

ErrorStats::ErrorStats(const Pipeline& p) {
    const HardwareConfig& c = p.scene().hardware;
    lod_frac_lsb_ = std::size_t(1) << Lambda::frac_bits;
    contour_lsb_ = std::ldexp(1.0, int(c.contour_frac_bits));
    stats_.resize(kStatCount);
    for (const Object& o : p.scene().objects) mappings_.push_back(o.mapping);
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
    // Free forms (docs/stage_volume.md): the mapping's stage-local target is 1 LSB of its
    // format at the default CORDIC iterations; the e2e values add the hit's quantisation.
    const double angle_lsb = std::ldexp(1.0, int(c.volume_angle_frac_bits));
    const double coord_lsb = std::ldexp(1.0, int(c.volume_coord_frac_bits));
    vol_lsb_ = {angle_lsb, angle_lsb, coord_lsb};
    set(kVolULocal, "vol.u local", "LSB of U", 1.0, std::nullopt);
    set(kVolVLocal, "vol.v local", "LSB of V", 1.0, std::nullopt);
    set(kVolWLocal, "vol.w local", "LSB of W", 1.0, std::nullopt);
    set(kVolUE2E, "vol.u e2e", "LSB of U", std::nullopt, std::nullopt);
    set(kVolVE2E, "vol.v e2e", "LSB of V", std::nullopt, std::nullopt);
    set(kSurfLodStudy, "surf.lod paper-ellipse", "1 level", std::nullopt, std::nullopt);
    volume_first_ = stats_.size(); // the volume path's, when the scene uses it
    if (p.freeform() && p.freeform()->volume())
        for (const ErrorStat& s : volume_error_stats()) stats_.push_back(s);
    // A 2D chain's (docs/stage_chain.md): the offsets against the double sum of the same 8-bit
    // samples (local: only their rounding) and of the links' end-to-end goldens; the chained
    // texture's colour against its golden read at the golden offsets (report: a coordinate
    // moved by an 8-bit sample is only as exact as that sample).
    chain_first_ = stats_.size();
    if (std::any_of(p.scene().objects.begin(), p.scene().objects.end(),
                    [](const Object& o) { return !o.texture_chain.empty(); })) {
        const std::size_t n = stats_.size();
        stats_.resize(n + kChainStats);
        set(int(n + kChainDuLocal), "chain.du local", "1/256 texel (s16.8)", 1.0, std::nullopt);
        set(int(n + kChainDvLocal), "chain.dv local", "1/256 texel (s16.8)", 1.0, std::nullopt);
        set(int(n + kChainDuE2E), "chain.du e2e", "1/256 texel (s16.8)", std::nullopt,
            std::nullopt);
        set(int(n + kChainDvE2E), "chain.dv e2e", "1/256 texel (s16.8)", std::nullopt,
            std::nullopt);
        set(int(n + kChainedTriE2E), "chained trilinear e2e", "8-bit LSB", std::nullopt,
            std::nullopt);
    }
}

void ErrorStats::add_freeform(const PixelResult& px) {
    const FreeformResult& f = *px.freeform;
    const bool angular = mappings_[std::size_t(px.object)] != VolumeMapping::Linear;
    // U of an angular mapping is a turn: differences are taken modulo 1 (the seam).
    auto du = [&](double a, double b) {
        double d = a - b;
        if (angular) d -= std::round(d);
        return std::fabs(d);
    };
    stats_[kVolULocal].add(du(f.map.u.to_double(), f.map_local.u) * vol_lsb_[0], px);
    stats_[kVolUE2E].add(du(f.map.u.to_double(), f.map_e2e.u) * vol_lsb_[0], px);
    const double v_lsb = angular ? vol_lsb_[1] : vol_lsb_[2];
    const double w_lsb = vol_lsb_[2];
    stats_[kVolVLocal].add(std::fabs(f.map.v.to_double() - f.map_local.v) * v_lsb, px);
    stats_[kVolVE2E].add(std::fabs(f.map.v.to_double() - f.map_e2e.v) * v_lsb, px);
    stats_[kVolWLocal].add(std::fabs(f.map.w.to_double() - f.map_local.w) * w_lsb, px);
    if (px.texture) {
        // The paper's diameter against the ray-differential ellipse, both limited to the
        // texture's levels (what the sample can show).
        const double last = double(f.last_level);
        const double paper = std::clamp(f.lambda_paper, 0.0, last);
        const double ellipse = std::clamp(f.lambda_ellipse, 0.0, last);
        if (!std::isnan(paper) && !std::isnan(ellipse))
            stats_[kSurfLodStudy].add(std::fabs(paper - ellipse), px);
    }
}

void ErrorStats::add(const PixelResult& px) {
    if (px.object < 0) return;
    if (px.freeform) add_freeform(px);
    const PerspectiveOut& p = px.persp;
    const double lsb_uv = 256.0;
    // Stage-local perspective: valid, unsaturated pixels (saturation is flagged, by design).
    // (A free form has no perspective stage.)
    if (!px.freeform) {
        if (!(p.flags & kSaturatedU))
            stats_[kPerspU].add(std::fabs(p.u.to_double() - px.persp_local.u) * lsb_uv, px);
        if (!(p.flags & kSaturatedV))
            stats_[kPerspV].add(std::fabs(p.v.to_double() - px.persp_local.v) * lsb_uv, px);
        if (!(p.flags & kSaturatedU))
            stats_[kPerspUE2E].add(std::fabs(p.u.to_double() - px.persp_e2e.u) * lsb_uv, px);
        if (!(p.flags & kSaturatedV))
            stats_[kPerspVE2E].add(std::fabs(p.v.to_double() - px.persp_e2e.v) * lsb_uv, px);
    }

    auto add_sample = [&](const SampleResult& s) {
        const double l = double(lod_frac_lsb_);
        stats_[kLodLocal].add(std::fabs(s.lod.lambda.to_double() - s.lambda_local) * l, px);
        stats_[kLodE2E].add(std::fabs(s.lod.lambda.to_double() - s.lambda_e2e) * l, px);
        stats_[kTriLocal].add(color_error(s.tri.color, s.color_local), px);
        stats_[kTriE2E].add(color_error(s.tri.color, s.color_e2e), px);
    };
    if (px.chain_count > 0) {
        // The links are lookups of their own; the moved texture's e2e colour has its own row.
        for (int k = 0; k < px.chain_count; ++k) add_sample(px.chain[std::size_t(k)].sample);
        const std::size_t n = chain_first_;
        const SampleResult& s = *px.texture;
        const double l = double(lod_frac_lsb_);
        stats_[kLodLocal].add(std::fabs(s.lod.lambda.to_double() - s.lambda_local) * l, px);
        stats_[kLodE2E].add(std::fabs(s.lod.lambda.to_double() - s.lambda_e2e) * l, px);
        stats_[kTriLocal].add(color_error(s.tri.color, s.color_local), px);
        stats_[n + kChainedTriE2E].add(color_error(s.tri.color, s.color_e2e), px);
        const double du = px.offset.du.to_double(), dv = px.offset.dv.to_double();
        stats_[n + kChainDuLocal].add(std::fabs(du - px.offset_local[0]) * lsb_uv, px);
        stats_[n + kChainDvLocal].add(std::fabs(dv - px.offset_local[1]) * lsb_uv, px);
        stats_[n + kChainDuE2E].add(std::fabs(du - px.offset_e2e[0]) * lsb_uv, px);
        stats_[n + kChainDvE2E].add(std::fabs(dv - px.offset_e2e[1]) * lsb_uv, px);
    } else if (px.texture) {
        add_sample(*px.texture);
    }
    if (px.contour) {
        const ContourResult& c = *px.contour;
        add_sample(c.shape);
        if (c.inside_textured) add_sample(c.inside);
        if (c.outside_textured) add_sample(c.outside);
        const double t = c.out.t.to_double();
        stats_[kContourLocal].add(std::fabs(t - c.t_local) * contour_lsb_, px);
        stats_[kContourDivision].add(std::fabs(t - c.t_exact) * contour_lsb_, px);
    }
    if (px.volume) add_volume_errors(stats_, volume_first_, *px.volume, px);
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
    if (px.freeform) {
        const FreeformResult& f = *px.freeform;
        const MappingIn& c = f.hit.coord;
        s << std::setprecision(10) << ": hit " << c.x.to_double() << ", " << c.y.to_double() << ", "
          << c.z.to_double() << " (exact " << f.object_point.x << ", " << f.object_point.y << ", "
          << f.object_point.z << "), D^2 " << f.hit.dist2.to_double() << ", d "
          << f.hit.plane_dist.to_double() << "; U " << f.map.u.to_double() << " (golden "
          << f.map_local.u << ", exact " << f.map_e2e.u << "), V " << f.map.v.to_double()
          << " (golden " << f.map_local.v << ", exact " << f.map_e2e.v << "), flags "
          << int(f.map.flags) << ", lod flags " << int(f.lod.flags);
    } else {
        s << std::setprecision(10) << ": u " << p.u.to_double() << " (golden " << px.persp_local.u
          << ", exact " << px.persp_e2e.u << "), v " << p.v.to_double() << " (golden "
          << px.persp_local.v << ", exact " << px.persp_e2e.v << "), W " << p.w_mant.to_double()
          << "*2^" << p.w_exp << ", flags " << int(p.flags);
    }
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
