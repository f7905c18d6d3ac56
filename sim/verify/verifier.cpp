#include "verify/verifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "unit/golden_lookup.hpp"

namespace texsim::verify {

namespace {

// texsim's u, v container (s16.8, D3D11's minimum): lookups whose exact coordinate lies
// beyond it are outside what the rules require of such a unit and are not checked.
constexpr double kCoordinateRange = 32768;

QuadD to_double(const Quad& q) {
    QuadD d;
    for (int k = 0; k < 4; ++k) d[std::size_t(k)] = texsim::to_double(q[std::size_t(k)]);
    return d;
}

Interval clamp01(Interval i) {
    return {std::clamp(i.lo, 0.0, 1.0), std::clamp(i.hi, 0.0, 1.0)};
}

Interval widen(double x, double by) {
    return clamp01({x - by, x + by});
}

// The exact coordinates and their derivatives per pixel step, from the plane the end-to-end
// golden uses: u = N_u/W with N = a·x + b·y + c, so ∂u/∂x = (a_u − u·a_w)/W.
struct Exact {
    bool ok = false;
    double u = 0, v = 0;
    Derivatives d;
};

Exact exact_at(const PerspectiveSetup& s, int x, int y) {
    const PerspectiveGolden g = perspective_golden_exact(s, x, y);
    Exact e;
    if (g.behind) return e;
    e.ok = true;
    e.u = g.u;
    e.v = g.v;
    e.d.dudx = (s.a_exact[0] - g.u * s.a_exact[2]) / g.w;
    e.d.dvdx = (s.a_exact[1] - g.v * s.a_exact[2]) / g.w;
    e.d.dudy = (s.b_exact[0] - g.u * s.b_exact[2]) / g.w;
    e.d.dvdy = (s.b_exact[1] - g.v * s.b_exact[2]) / g.w;
    return e;
}

// Margin of an 8-bit colour against a per-channel range widened by the tolerance; the worst
// channel (its index in `channel`).
double colour_margin(const Rgba8& c, const ColourRange& r, double tol, int& channel) {
    double m = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
        const double mk = Interval{r.lo[k] - tol, r.hi[k] + tol}.margin(double(c[k]));
        if (mk < m) {
            m = mk;
            channel = k;
        }
    }
    return m;
}

const char* kChannel[4] = {"R", "G", "B", "T"};

} // namespace

const char* stage_name(Stage s) {
    switch (s) {
    case Stage::Perspective:
        return "perspective";
    case Stage::Lod:
        return "lod";
    case Stage::Level:
        return "level";
    case Stage::Address:
        return "address";
    case Stage::Filter:
        return "filter";
    case Stage::Final:
        return "final";
    }
    return "?";
}

const char* stage_unit(Stage s) {
    switch (s) {
    case Stage::Perspective:
    case Stage::Address:
        return "texel";
    case Stage::Lod:
    case Stage::Level:
        return "level";
    case Stage::Filter:
    case Stage::Final:
        return "8-bit LSB";
    }
    return "";
}

// One pixel's smallest margin per stage (a pixel may have several lookups).
struct Verifier::PixelChecks {
    std::array<std::optional<Worst>, kStages> worst;
    void add(Stage s, const Worst& w) {
        auto& slot = worst[std::size_t(s)];
        if (!slot || w.margin < slot->margin) slot = w;
    }
};

Verifier::Verifier(const Pipeline& pipeline, Profile profile)
    : pipeline_(pipeline), profile_(std::move(profile)),
      footprint_levels_(pipeline.scene().hardware.lod_footprint == 1 ? 1.0 : 0.0) {
    report_.profile = profile_.name;
    for (const MipChain& chain : pipeline_.textures()) {
        std::vector<ColourRange> ranges;
        for (const MipLevel& l : chain.levels) {
            ColourRange r = ColourRange::empty();
            for (const Rgba8& t : l.texels) {
                const auto d = texsim::to_double(t);
                r.include({d, d});
            }
            ranges.push_back(r);
        }
        level_ranges_.push_back(std::move(ranges));
    }
}

// Every value one level's lookup may give for exact coordinates (u, v) (level-0 texels): per
// channel, the union over the candidate texels (NEAREST) or quads with their weight boxes
// (LINEAR), as dEQP's isLinearSampleResultValid enumerates them. A box of more than 256
// candidates (toward a horizon) is bounded by the whole level's range (and the border colour).
ColourRange Verifier::allowed_level(const BoundTexture& t, double u, double v, int level) const {
    const auto& size = t.address.level_size[std::size_t(level)];
    const auto& base = t.address.level_size[0];
    const Interval bu = coordinate_bounds(u, base[0], size[0], profile_);
    const Interval bv = coordinate_bounds(v, base[1], size[1], profile_);
    const bool linear = t.binding.filter != Filter::Nearest;
    const double shift = linear ? 0.5 : 0.0;
    const double i_lo = std::floor(bu.lo - shift), i_hi = std::floor(bu.hi - shift);
    const double j_lo = std::floor(bv.lo - shift), j_hi = std::floor(bv.hi - shift);
    const MipLevel& l = t.chain->levels[std::size_t(level)];
    const auto texel = [&](std::int64_t i, std::int64_t j) {
        const std::int64_t wi = wrap(t.binding.wrap_s, i, size[0]);
        const std::int64_t wj = wrap(t.binding.wrap_t, j, size[1]);
        return (wi < 0 || wj < 0) ? texsim::to_double(t.binding.border)
                                  : texsim::to_double(l.at(int(wi), int(wj)));
    };
    if ((i_hi - i_lo + 1) * (j_hi - j_lo + 1) > 256) {
        const std::size_t chain = std::size_t(t.chain - pipeline_.textures().data());
        ColourRange r = level_ranges_[chain][std::size_t(level)];
        if (t.binding.wrap_s == Wrap::ClampToBorder || t.binding.wrap_t == Wrap::ClampToBorder) {
            const auto b = texsim::to_double(t.binding.border);
            r.include({b, b});
        }
        return r;
    }
    ColourRange r = ColourRange::empty();
    for (double j = j_lo; j <= j_hi; j += 1) {
        for (double i = i_lo; i <= i_hi; i += 1) {
            const auto ii = std::int64_t(i), jj = std::int64_t(j);
            if (!linear) {
                const auto d = texel(ii, jj);
                r.include({d, d});
                continue;
            }
            const QuadD q = {texel(ii, jj), texel(ii + 1, jj), texel(ii, jj + 1),
                             texel(ii + 1, jj + 1)};
            const Interval a = clamp01({bu.lo - 0.5 - i, bu.hi - 0.5 - i});
            const Interval b = clamp01({bv.lo - 0.5 - j, bv.hi - 0.5 - j});
            r.include(bilinear_range(q, a, b));
        }
    }
    return r;
}

void Verifier::check_lookup(const BoundTexture& t, const SampleResult& r, const PixelResult& px,
                            bool first, PixelChecks& c) {
    const Exact e = exact_at(t.persp, px.x, px.y);
    if (!e.ok) {
        ++report_.no_exact;
        return;
    }
    if (!(std::fabs(e.u) < kCoordinateRange && std::fabs(e.v) < kCoordinateRange) ||
        (first && (px.persp.flags & (kSaturatedU | kSaturatedV)))) {
        ++report_.out_of_range;
        return;
    }
    const auto& base = t.address.level_size[0];
    const Profile& p = profile_;

    // Perspective: the u, v handed on (the pixel's first lookup's).
    if (first) {
        const Interval bu = coordinate_bounds(e.u, base[0], base[0], p);
        const Interval bv = coordinate_bounds(e.v, base[1], base[1], p);
        const double u = px.persp.u.to_double(), v = px.persp.v.to_double();
        c.add(Stage::Perspective, {px.x, px.y, u, bu, bu.margin(u), "u"});
        c.add(Stage::Perspective, {px.x, px.y, v, bv, bv.margin(v), "v"});
    }
    if (r.lod.flags & kNoW) return;

    // LOD: λ against the scale-factor bounds, the footprint's level offset taken as a bias.
    const LodClamp clamp{t.binding.lod_bias + footprint_levels_, t.binding.min_lod,
                         t.binding.max_lod};
    const Interval lam = lambda_bounds(e.d, clamp, p);
    const double lambda = r.lod.lambda.to_double();
    c.add(Stage::Lod, {px.x, px.y, lambda, lam, lam.margin(lambda), "lambda"});
    if (first && !(r.lod.flags & (kClampedLow | kClampedHigh))) {
        const double rho = rho_max(e.d);
        if (rho > 0 && std::isfinite(rho)) {
            const double off = lambda - clamp.bias - std::log2(rho);
            LambdaOffset& o = report_.lambda_offset;
            o.min = o.count ? std::min(o.min, off) : off;
            o.max = o.count ? std::max(o.max, off) : off;
            o.sum += off;
            ++o.count;
        }
    }

    // Level selection: d' = clamp(λ, 0, q); LINEAR mipmap d_hi = ⌊d'⌋, δ = frac(d')
    // (mip_weight_bits); NEAREST mipmap ⌈d' + ½⌉ − 1 or ⌊d' + ½⌋.
    const int q = t.lod.levels - 1;
    const bool trilinear = t.binding.filter == Filter::Trilinear;
    const double dw = std::ldexp(1.0, -p.mip_weight_bits);
    const Interval d_allowed{std::clamp(lam.lo, 0.0, double(q)),
                             std::clamp(lam.hi, 0.0, double(q))};
    std::vector<std::pair<int, Interval>> levels; // (d_hi, δ) allowed, for the final colour
    if (trilinear) {
        const Interval dl{d_allowed.lo - dw, d_allowed.hi + dw};
        const double d = double(r.lod.fine) + r.lod.gamma.to_double();
        c.add(Stage::Level, {px.x, px.y, d, dl, dl.margin(d), "d_hi + delta"});
        for (int n = int(std::floor(d_allowed.lo)); n <= int(std::floor(d_allowed.hi)); ++n) {
            const Interval delta{std::max(d_allowed.lo, double(n)) - n,
                                 std::min(d_allowed.hi, double(n + 1)) - n};
            levels.push_back({n, clamp01({delta.lo - dw, delta.hi + dw})});
        }
    } else {
        const Interval nl{std::clamp(std::ceil(lam.lo + 0.5) - 1, 0.0, double(q)),
                          std::clamp(std::floor(lam.hi + 0.5), 0.0, double(q))};
        const double d = r.lod.fine;
        c.add(Stage::Level, {px.x, px.y, d, nl, nl.margin(d), "level"});
        for (int n = int(nl.lo); n <= int(nl.hi); ++n) levels.push_back({n, Interval{0, 0}});
    }

    // Address: per level used, the wrapped indices and weights against the coordinate bounds.
    const bool linear = t.binding.filter != Filter::Nearest;
    const auto check_level = [&](const LevelAddress& a) {
        const auto& size = t.address.level_size[a.level];
        const Interval bu = coordinate_bounds(e.u, base[0], size[0], p);
        const Interval bv = coordinate_bounds(e.v, base[1], size[1], p);
        const std::string level = "level " + std::to_string(a.level) + " ";
        const AxisMargin mu = axis_margin(bu, {a.i[0], a.i[1], linear ? a.alpha.to_double() : 0},
                                          t.binding.wrap_s, size[0], linear);
        const AxisMargin mv = axis_margin(bv, {a.j[0], a.j[1], linear ? a.beta.to_double() : 0},
                                          t.binding.wrap_t, size[1], linear);
        c.add(Stage::Address, {px.x, px.y, mu.coordinate, bu, mu.margin, level + "u"});
        c.add(Stage::Address, {px.x, px.y, mv.coordinate, bv, mv.margin, level + "v"});
    };
    check_level(r.addr.fine);
    if (r.addr.two_levels) check_level(r.addr.coarse);

    // Filter: the unit's own texels, its weights within their precision.
    const double ww = std::ldexp(1.0, -p.subtexel_bits);
    const auto level_blend = [&](const LevelAddress& a) {
        const QuadD quad = to_double(indexed_quad(*t.chain, a, t.binding.border));
        if (!linear) return ColourRange{quad[0], quad[0]};
        return bilinear_range(quad, widen(a.alpha.to_double(), ww), widen(a.beta.to_double(), ww));
    };
    ColourRange blend = level_blend(r.addr.fine);
    if (r.addr.two_levels)
        blend = lerp_range(blend, level_blend(r.addr.coarse), widen(r.lod.gamma.to_double(), dw));
    int ch = 0;
    const double fm = colour_margin(r.tri.color, blend, p.colour_tolerance, ch);
    c.add(Stage::Filter, {px.x,
                          px.y,
                          double(r.tri.color[std::size_t(ch)]),
                          {blend.lo[std::size_t(ch)] - p.colour_tolerance,
                           blend.hi[std::size_t(ch)] + p.colour_tolerance},
                          fm,
                          kChannel[ch]});

    // Final: the colour against everything the exact plane allows — only where the lookup is
    // the pixel's colour (no contour blend after it).
    if (!first || px.contour) return;
    ColourRange all = ColourRange::empty();
    for (const auto& [n, delta] : levels) {
        const ColourRange fine = allowed_level(t, e.u, e.v, n);
        if (!trilinear || n + 1 > q) {
            all.include(fine);
            continue;
        }
        all.include(lerp_range(fine, allowed_level(t, e.u, e.v, n + 1), delta));
    }
    const double m = colour_margin(px.color, all, p.colour_tolerance, ch);
    c.add(Stage::Final, {px.x,
                         px.y,
                         double(px.color[std::size_t(ch)]),
                         {all.lo[std::size_t(ch)] - p.colour_tolerance,
                          all.hi[std::size_t(ch)] + p.colour_tolerance},
                         m,
                         kChannel[ch]});
}

void Verifier::add(const PixelResult& px) {
    ++report_.pixels;
    if (px.freeform) {
        ++report_.free_form;
        return;
    }
    if (px.object < 0) {
        ++report_.background;
        return;
    }
    const PlaneSetup& plane = pipeline_.planes()[std::size_t(px.object)];
    PixelChecks c;
    if (plane.texture && px.texture) {
        if (px.chain_count == 0) {
            check_lookup(*plane.texture, *px.texture, px, true, c);
        } else {
            ++report_.chained;
            for (int k = 0; k < px.chain_count; ++k)
                check_lookup(plane.chain[std::size_t(k)], px.chain[std::size_t(k)].sample, px,
                             false, c);
        }
    }
    if (plane.shape && px.contour) {
        ++report_.contour;
        check_lookup(*plane.shape, px.contour->shape, px, true, c);
        if (plane.inside && px.contour->inside_textured)
            check_lookup(*plane.inside, px.contour->inside, px, false, c);
        if (plane.outside && px.contour->outside_textured)
            check_lookup(*plane.outside, px.contour->outside, px, false, c);
    }
    if (!plane.texture && !plane.shape) ++report_.untextured;
    bool any = false, inside = true;
    for (std::size_t s = 0; s < kStages; ++s) {
        if (!c.worst[s]) continue;
        any = true;
        StageResult& st = report_.stages[s];
        ++st.checked;
        const Worst& w = *c.worst[s];
        // NaN (no candidate coordinate) compares false: count it outside.
        if (!(w.margin >= 0)) {
            ++st.outside;
            inside = false;
        }
        if (!st.worst || w.margin < st.worst->margin) st.worst = w;
    }
    if (any) {
        ++report_.checked;
        if (inside) ++report_.conforming;
    } else if (plane.texture || plane.shape) {
        ++report_.unchecked;
    }
}

} // namespace texsim::verify
