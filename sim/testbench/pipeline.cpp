#include "testbench/pipeline.hpp"

#include <algorithm>

#include "testbench/freeform.hpp"
#include "testbench/golden_lookup.hpp"

namespace texsim {

namespace {

// The golden lookup of one level (golden_lookup.hpp) for this path's bindings.
std::array<double, 4> golden_level(const BoundTexture& t, double u, double v, int level) {
    return texsim::golden_level(t.address, *t.chain, t.binding, u, v, level);
}

// Nearest visible plane first: the larger W = 1/τ is the nearer hit. Compared on the
// normalised (exponent, mantissa) pair, in integers.
bool nearer(const PerspectiveOut& a, const PerspectiveOut& b) {
    if (a.w_exp != b.w_exp) return a.w_exp > b.w_exp;
    return a.w_mant.raw() > b.w_mant.raw();
}

TrilinearOut filter_nearest(const TrilinearUnit& unit, const BoundTexture& t, const AddressOut& a,
                            LodWeight, std::array<double, 4>* local) {
    const Quad fine = fetch_quad(*t.chain, a.fine, t.binding.border);
    if (local) *local = to_double(fine[0]);
    return unit.nearest(fine);
}

TrilinearOut filter_bilinear(const TrilinearUnit& unit, const BoundTexture& t, const AddressOut& a,
                             LodWeight, std::array<double, 4>* local) {
    const Quad fine = fetch_quad(*t.chain, a.fine, t.binding.border);
    const LevelAddress& f = a.fine;
    if (local) *local = bilinear_golden(fine, f.alpha.to_double(), f.beta.to_double());
    return unit.bilinear(fine, f.alpha, f.beta);
}

// Trilinear: the second level only where the address says γ > 0 (a data decision, not a mode).
TrilinearOut filter_trilinear(const TrilinearUnit& unit, const BoundTexture& t, const AddressOut& a,
                              LodWeight gamma, std::array<double, 4>* local) {
    if (!a.two_levels) return filter_bilinear(unit, t, a, gamma, local);
    const Quad fine = fetch_quad(*t.chain, a.fine, t.binding.border);
    const Quad coarse = fetch_quad(*t.chain, a.coarse, t.binding.border);
    const LevelAddress& f = a.fine;
    const LevelAddress& c = a.coarse;
    if (local)
        *local = trilinear_golden(fine, coarse, f.alpha.to_double(), f.beta.to_double(),
                                  c.alpha.to_double(), c.beta.to_double(), gamma.to_double());
    return unit.trilinear(TrilinearIn{fine, coarse, f.alpha, f.beta, c.alpha, c.beta, gamma});
}

FilterFn filter_function(Filter f) {
    switch (f) {
    case Filter::Nearest:
        return filter_nearest;
    case Filter::Bilinear:
        return filter_bilinear;
    case Filter::Trilinear:
        return filter_trilinear;
    }
    return filter_trilinear;
}

} // namespace

Quad fetch_quad(const MipChain& chain, const LevelAddress& a, const Rgba8& border) {
    const MipLevel& l = chain.levels[a.level];
    Quad q;
    for (int k = 0; k < 4; ++k) {
        q[k] = (a.border_mask >> k & 1) ? border : l.at(a.i[k & 1], a.j[k >> 1]);
    }
    return q;
}

BoundTexture Pipeline::bind(const Object& plane, const TextureBinding& b) {
    BoundTexture t;
    t.plane = &plane;
    t.chain = &chains_[b.texture];
    t.binding = b;
    // The mipmap effect switched off: every binding samples level 0 only.
    const int levels = scene_.effects.mipmap ? t.chain->levels_count() : 1;
    const MipLevel& l0 = t.chain->levels[0];
    t.persp = make_perspective_setup(view_, plane, l0.width, l0.height, scene_.hardware);
    t.address = make_address_setup(*t.chain, b);
    t.lod = make_lod_setup(view_, plane, l0.width, l0.height, levels, b, scene_.hardware);
    t.filter = filter_function(b.filter);
    t.fast.emplace(t, persp_, lod_, address_, scene_.hardware);
    return t;
}

Pipeline::Pipeline(const Scene& scene, PipelineOptions options)
    : scene_(scene), view_(make_view(scene.camera)), persp_(scene.hardware), lod_(scene.hardware),
      address_(scene.hardware), trilinear_(scene.hardware), options_(options),
      footprint_levels_(Lambda::from_int(scene.hardware.lod_footprint == 1 ? 1 : 0)) {
    chains_.reserve(scene_.textures.size());
    for (const TextureDesc& d : scene_.textures) chains_.push_back(make_texture(d));
    planes_.reserve(scene_.objects.size());
    for (const Object& o : scene_.objects) {
        PlaneSetup p;
        p.free_form = is_free_form(o.kind);
        if (p.free_form) {
            planes_.push_back(std::move(p));
            continue;
        }
        p.color = o.color;
        p.persp = make_perspective_setup(view_, o, 1, 1, scene_.hardware);
        if (o.texture) p.texture = bind(o, *o.texture);
        if (o.contour) {
            has_contour_ = has_contour_ || scene_.effects.contour;
            p.shape = bind(o, o.contour->shape);
            if (o.contour->inside.texture) p.inside = bind(o, *o.contour->inside.texture);
            if (o.contour->outside.texture) p.outside = bind(o, *o.contour->outside.texture);
        }
        planes_.push_back(std::move(p));
    }
    if (has_contour_) contour_.emplace(scene_.hardware);
    // Row sets, after planes_ stops moving.
    for (PlaneSetup& p : planes_) {
        if (p.free_form) continue;
        p.rows = row_sets_.size();
        row_sets_.push_back(&p.persp);
        for (std::optional<BoundTexture>* t : {&p.texture, &p.shape, &p.inside, &p.outside}) {
            if (!*t) continue;
            (*t)->rows = row_sets_.size();
            row_sets_.push_back(&(*t)->persp);
        }
    }
    for (const Object& o : scene_.objects) {
        if (is_free_form(o.kind)) {
            freeform_ = std::make_unique<FreeformPath>(scene_, view_, chains_);
            break;
        }
    }
}

std::vector<std::string> Pipeline::stage_names() const {
    std::vector<std::string> n;
    const bool planes = std::any_of(planes_.begin(), planes_.end(),
                                    [](const PlaneSetup& p) { return !p.free_form; });
    const bool textured = std::any_of(planes_.begin(), planes_.end(),
                                      [](const PlaneSetup& p) { return p.texture || p.shape; }) ||
                          (freeform_ && freeform_->any_texture());
    if (planes) n.push_back("perspective");
    if (freeform_) n.insert(n.end(), {"hit", "mapping"});
    if (textured) n.insert(n.end(), {"lod", "address", "fetch", "filter"});
    if (freeform_ && freeform_->volume()) {
        n.push_back("volume");
        if (freeform_->volume()->has_march()) n.push_back("march");
    }
    if (has_contour_) n.push_back("contour");
    return n;
}

std::vector<Filter> Pipeline::filters() const {
    std::vector<Filter> used;
    for (Filter f : {Filter::Nearest, Filter::Bilinear, Filter::Trilinear}) {
        for (const PlaneSetup& p : planes_) {
            bool uses = false;
            for (const std::optional<BoundTexture>* t :
                 {&p.texture, &p.shape, &p.inside, &p.outside})
                uses = uses || (*t && (*t)->binding.filter == f);
            if (uses) {
                used.push_back(f);
                break;
            }
        }
    }
    return used;
}
Pipeline::~Pipeline() = default;

std::vector<PerspectiveNumerators> Pipeline::start_row(int x0, int y) const {
    std::vector<PerspectiveNumerators> n;
    n.reserve(row_sets_.size());
    for (const PerspectiveSetup* s : row_sets_) n.push_back(PerspectiveUnit::evaluate(*s, x0, y));
    return n;
}

void Pipeline::step_row(std::vector<PerspectiveNumerators>& rows, int k) const {
    for (std::size_t i = 0; i < row_sets_.size(); ++i)
        rows[i] = PerspectiveUnit::ahead(*row_sets_[i], rows[i], k);
}

void Pipeline::step_row(std::vector<PerspectiveNumerators>& rows) const {
    for (std::size_t i = 0; i < row_sets_.size(); ++i)
        PerspectiveUnit::step_x(*row_sets_[i], rows[i]);
}

SampleResult Pipeline::sample(const BoundTexture& t, const std::vector<PerspectiveNumerators>& rows,
                              int x, int y, PerspectiveOut* persp_out, PerspectiveGolden* local,
                              PerspectiveGolden* e2e_out) const {
    SampleResult r;
    const bool goldens = options_.goldens;
    const PerspectiveNumerators& n = rows[t.rows];
    const PerspectiveOut p = persp_.divide(t.persp, n);
    if (persp_out) *persp_out = p;
    PerspectiveGolden e2e;
    if (goldens) {
        e2e = perspective_golden_exact(t.persp, x, y);
        if (local) *local = perspective_golden_local(t.persp, n);
        if (e2e_out) *e2e_out = e2e;
    }

    const LodIn li{p.w_mant, p.w_exp, x, y};
    r.lod = lod_.compute(t.lod, li);
    r.addr = address_.compute(t.address, p.u, p.v, r.lod);
    r.tri = t.filter(trilinear_, t, r.addr, r.lod.gamma, goldens ? &r.color_local : nullptr);
    if (!goldens) return r;
    r.lambda_local = lod_golden_local(t.lod, li, scene_.hardware).lambda;

    // End to end: exact plane → exact λ (by the formula the configuration selects) → double
    // address and blend.
    const MipLevel& l0 = t.chain->levels[0];
    r.study = lod_study(view_, *t.plane, l0.width, l0.height, scene_.hardware, x, y);
    const double unbiased = scene_.hardware.lod_distance ? r.study.paper_exact_d : r.study.paper_z;
    const LodGolden g = lod_select(t.lod, unbiased);
    r.lambda_e2e = g.lambda;
    r.color_e2e = golden_level(t, e2e.u, e2e.v, g.fine);
    if (g.coarse != g.fine && g.gamma > 0) {
        const auto c = golden_level(t, e2e.u, e2e.v, g.coarse);
        for (int k = 0; k < 4; ++k) r.color_e2e[k] += g.gamma * (c[k] - r.color_e2e[k]);
    }
    return r;
}

int Pipeline::visible_object(const std::vector<PerspectiveNumerators>& rows) const {
    // One plane: divide() flags kBehindEye exactly when N_w ≤ 0, so no division is needed.
    if (planes_.size() == 1) return rows[planes_[0].rows].n[2] > 0 ? 0 : -1;
    int object = -1;
    PerspectiveOut best;
    for (std::size_t i = 0; i < planes_.size(); ++i) {
        const PerspectiveOut p = persp_.divide(planes_[i].persp, rows[planes_[i].rows]);
        if (!p.valid()) continue;
        if (object < 0 || nearer(p, best)) {
            object = int(i);
            best = p;
        }
    }
    return object;
}

PixelResult Pipeline::evaluate(int x, int y, const std::vector<PerspectiveNumerators>& rows) const {
    PixelResult px;
    px.x = x;
    px.y = y;
    px.color = scene_.background;
    px.color_e2e = to_double(scene_.background);

    PerspectiveOut best;
    for (std::size_t i = 0; i < planes_.size(); ++i) {
        if (planes_[i].free_form) continue;
        const PerspectiveOut p = persp_.divide(planes_[i].persp, rows[planes_[i].rows]);
        if (!p.valid()) continue;
        if (px.object < 0 || nearer(p, best)) {
            px.object = int(i);
            best = p;
        }
    }
    // A free form nearer than the visible plane (or with no plane) takes the pixel.
    if (freeform_ && freeform_->evaluate(x, y, px)) return px;
    if (px.object < 0) return px;
    const PlaneSetup& plane = planes_[std::size_t(px.object)];
    px.persp = best;
    if (options_.goldens) {
        px.persp_local = perspective_golden_local(plane.persp, rows[plane.rows]);
        px.persp_e2e = perspective_golden_exact(plane.persp, x, y);
    }
    px.color = plane.color;
    px.color_e2e = to_double(plane.color);

    if (plane.texture) {
        // The first texture's coordinates are the pixel's reported perspective values.
        px.texture = sample(*plane.texture, rows, x, y, &px.persp, &px.persp_local, &px.persp_e2e);
        px.color = px.texture->tri.color;
        px.color_e2e = px.texture->color_e2e;
    }
    if (plane.shape) {
        const ContourBinding& cb = *scene_.objects[std::size_t(px.object)].contour;
        ContourResult c;
        c.shape = sample(*plane.shape, rows, x, y, plane.texture ? nullptr : &px.persp,
                         plane.texture ? nullptr : &px.persp_local,
                         plane.texture ? nullptr : &px.persp_e2e);
        Rgba8 in = cb.inside.color, out = cb.outside.color;
        std::array<double, 4> in_e2e = to_double(in), out_e2e = to_double(out);
        if (plane.inside) {
            c.inside = sample(*plane.inside, rows, x, y);
            c.inside_textured = true;
            in = c.inside.tri.color;
            in_e2e = c.inside.color_e2e;
        }
        if (plane.outside) {
            c.outside = sample(*plane.outside, rows, x, y);
            c.outside_textured = true;
            out = c.outside.tri.color;
            out_e2e = c.outside.color_e2e;
        }
        if (scene_.effects.contour) {
            // The contour stage wants log2 Ps, Ps the pixel's footprint in texels: λ without
            // the paper's filter-diameter factor 2 (lod.footprint = paper), so that an edge
            // stays 1.5 pixels wide rather than 3.
            const Blend t = c.shape.tri.unrounded[3];
            const Lambda ps = log2_ps(c.shape.lod.lambda);
            c.out = contour_->compute(t, ps, in, out);
            px.color = c.out.color;
            if (options_.goldens) {
                const double td = t.to_double() / 256.0, ld = ps.to_double();
                c.t_local = contour_golden_shift_add(td, ld);
                c.t_exact = contour_golden_exact(td, ld);
                c.t_e2e = contour_golden_exact(c.shape.color_e2e[3] / 256.0,
                                               c.shape.lambda_e2e - footprint_levels_.to_double());
                for (int k = 0; k < 4; ++k)
                    px.color_e2e[k] = out_e2e[k] + c.t_e2e * (in_e2e[k] - out_e2e[k]);
            }
        } else {
            px.color = in;
            px.color_e2e = in_e2e;
        }
        px.contour = c;
    }
    return px;
}

} // namespace texsim
