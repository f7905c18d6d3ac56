#include "unit/pipeline.hpp"

#include <algorithm>

#include "unit/freeform.hpp"
#include "unit/golden_lookup.hpp"

namespace texsim {

namespace {

// The golden lookup of one level (golden_lookup.hpp) for this path's bindings.
std::array<double, 4> golden_level(const BoundTexture& t, double u, double v, int level) {
    return texsim::golden_level(t.address, *t.chain, t.binding, u, v, level);
}

// A lookup's SampleResult from its stage outputs, the goldens 0, made in its slot: the
// texture's optional constructed in place, a link's or a contour's member assigned. No field
// is left from another pixel.
SampleResult& place(std::optional<SampleResult>& slot, const LodOut& lod, const AddressOut& addr,
                    const TrilinearOut& tri) {
    return slot.emplace(lod, addr, tri);
}

SampleResult& place(SampleResult& slot, const LodOut& lod, const AddressOut& addr,
                    const TrilinearOut& tri) {
    slot = SampleResult(lod, addr, tri);
    return slot;
}

// Nearest visible plane first: the larger W = 1/τ is the nearer hit. Compared on the
// normalised (exponent, mantissa) pair, in integers.
bool nearer(const PerspectiveOut& a, const PerspectiveOut& b) {
    if (a.w_exp != b.w_exp) return a.w_exp > b.w_exp;
    return a.w_mant.raw() > b.w_mant.raw();
}

TrilinearOut filter_nearest(const TrilinearUnit& unit, const TextureImage& image,
                            const Rgba8& border, const AddressOut& a, LodWeight) {
    return unit.nearest(fetch_quad(image, a.fine, border));
}

TrilinearOut filter_bilinear(const TrilinearUnit& unit, const TextureImage& image,
                             const Rgba8& border, const AddressOut& a, LodWeight) {
    const LevelAddress& f = a.fine;
    return unit.bilinear(fetch_quad(image, f, border), f.alpha, f.beta);
}

// Trilinear: the second level only where the address says γ > 0 (a data decision, not a mode).
TrilinearOut filter_trilinear(const TrilinearUnit& unit, const TextureImage& image,
                              const Rgba8& border, const AddressOut& a, LodWeight gamma) {
    if (!a.two_levels) return filter_bilinear(unit, image, border, a, gamma);
    const LevelAddress& f = a.fine;
    const LevelAddress& c = a.coarse;
    return unit.trilinear(TrilinearIn{fetch_quad(image, f, border), fetch_quad(image, c, border),
                                      f.alpha, f.beta, c.alpha, c.beta, gamma});
}

// The stage-local golden blends: the same texels and weights, in double.
std::array<double, 4> local_nearest(const TextureImage& image, const Rgba8& border,
                                    const AddressOut& a, LodWeight) {
    return to_double(fetch_quad(image, a.fine, border)[0]);
}

std::array<double, 4> local_bilinear(const TextureImage& image, const Rgba8& border,
                                     const AddressOut& a, LodWeight) {
    const LevelAddress& f = a.fine;
    return bilinear_golden(fetch_quad(image, f, border), f.alpha.to_double(), f.beta.to_double());
}

std::array<double, 4> local_trilinear(const TextureImage& image, const Rgba8& border,
                                      const AddressOut& a, LodWeight gamma) {
    if (!a.two_levels) return local_bilinear(image, border, a, gamma);
    const LevelAddress& f = a.fine;
    const LevelAddress& c = a.coarse;
    return trilinear_golden(fetch_quad(image, f, border), fetch_quad(image, c, border),
                            f.alpha.to_double(), f.beta.to_double(), c.alpha.to_double(),
                            c.beta.to_double(), gamma.to_double());
}

} // namespace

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

LocalFilterFn local_filter_function(Filter f) {
    switch (f) {
    case Filter::Nearest:
        return local_nearest;
    case Filter::Bilinear:
        return local_bilinear;
    case Filter::Trilinear:
        return local_trilinear;
    }
    return local_trilinear;
}

BoundTexture Pipeline::bind(const Object& plane, const TextureBinding& b) {
    BoundTexture t;
    t.plane = &plane;
    t.chain = &chains_[b.texture];
    t.image = &images_[b.texture];
    t.binding = b;
    // The mipmap effect switched off: every binding samples level 0 only.
    const int levels = scene_.effects.mipmap ? t.chain->levels_count() : 1;
    const MipLevel& l0 = t.chain->levels[0];
    t.persp = make_perspective_setup(view_, plane, l0.width, l0.height, scene_.hardware);
    t.address = make_address_setup(*t.chain, b, Layout(scene_.hardware.address_layout));
    t.lod = make_lod_setup(view_, plane, l0.width, l0.height, levels, b, scene_.hardware);
    t.study = make_lod_study_plane(view_, plane, l0.width, l0.height, scene_.hardware);
    t.filter = filter_function(b.filter);
    t.local_filter = local_filter_function(b.filter);
    t.fast.emplace(t, persp_, lod_, address_, scene_.hardware);
    return t;
}

Pipeline::Pipeline(const Scene& scene, PipelineOptions options)
    : scene_(scene), view_(make_view(scene.camera)), persp_(scene.hardware), lod_(scene.hardware),
      address_(scene.hardware), trilinear_(scene.hardware), options_(options),
      footprint_levels_(contour_input_offset(scene.hardware)) {
    chains_.reserve(scene_.textures.size());
    for (const TextureDesc& d : scene_.textures) chains_.push_back(make_texture(d));
    images_.reserve(chains_.size());
    for (const MipChain& c : chains_)
        images_.push_back(make_texture_image(c, Layout(scene_.hardware.address_layout)));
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
        for (std::size_t k = 0; k < o.texture_chain.size(); ++k) {
            const TextureChainLink& l = o.texture_chain[k];
            p.chain.push_back(bind(o, l.texture));
            p.links[k] = l.link;
        }
        if (o.contour) {
            has_contour_ = has_contour_ || scene_.effects.contour;
            p.shape = bind(o, o.contour->shape);
            if (o.contour->inside.texture) p.inside = bind(o, *o.contour->inside.texture);
            if (o.contour->outside.texture) p.outside = bind(o, *o.contour->outside.texture);
        }
        planes_.push_back(std::move(p));
    }
    if (has_contour_) contour_.emplace(scene_.hardware);
    for (std::size_t i = 0; i < planes_.size(); ++i) {
        if (planes_[i].free_form) continue;
        only_plane_ = only_plane_ == kNoPlane ? int(i) : kSeveralPlanes;
    }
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
        for (BoundTexture& c : p.chain) {
            c.rows = row_sets_.size();
            row_sets_.push_back(&c.persp);
        }
    }
    for (const Object& o : scene_.objects) {
        if (is_free_form(o.kind)) {
            freeform_ = std::make_unique<FreeformPath>(scene_, view_, chains_, images_);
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
    if (std::any_of(scene_.objects.begin(), scene_.objects.end(),
                    [](const Object& o) { return !o.texture_chain.empty(); }))
        n.push_back("chain");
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
            for (const BoundTexture& c : p.chain) uses = uses || c.binding.filter == f;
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

template <class Slot>
Pipeline::Lookup Pipeline::sample(const BoundTexture& t, const PerspectiveNumerators& n, int x,
                                  int y, Slot& slot, const Moved* moved) const {
    Lookup l;
    l.persp = persp_.divide(t.persp, n);
    const LodOut lod = lod_.compute(t.lod, LodIn{l.persp.w_mant, l.persp.w_exp, x, y});
    // The address reads the coordinates the chain moved (the LOD the unmoved pixel's).
    const TexCoord u = moved ? offset_coord(l.persp.u, moved->offset.du) : l.persp.u;
    const TexCoord v = moved ? offset_coord(l.persp.v, moved->offset.dv) : l.persp.v;
    const AddressOut addr = address_.compute(t.address, u, v, lod);
    SampleResult& r =
        place(slot, lod, addr, t.filter(trilinear_, *t.image, t.binding.border, addr, lod.gamma));
    if (options_.goldens) add_goldens(t, n, x, y, l, r, moved);
    return l;
}

void set_chain_offsets(const ChainLink* links, int width, int height, bool goldens,
                       PixelResult& px) {
    std::array<Rgba8, kMaxChainLinks> samples{};
    std::array<std::array<double, 4>, kMaxChainLinks> fixed{}, e2e{};
    for (int k = 0; k < px.chain_count; ++k) {
        const SampleResult& s = px.chain[std::size_t(k)].sample;
        samples[std::size_t(k)] = s.tri.color;
        fixed[std::size_t(k)] = to_double(s.tri.color);
        e2e[std::size_t(k)] = s.color_e2e;
    }
    px.offset = chain_offset(links, samples.data(), px.chain_count, width, height);
    px.offset_local = {}; // each on its own, as in reset()
    px.offset_e2e = {};
    if (!goldens) return;
    px.offset_local = chain_offset_golden(links, fixed.data(), px.chain_count, width, height);
    px.offset_e2e = chain_offset_golden(links, e2e.data(), px.chain_count, width, height);
}

ChainOffset Pipeline::chain_offset_of(const PlaneSetup& p, const Rgba8* links) const {
    const MipLevel& l0 = p.texture->chain->levels[0];
    return chain_offset(p.links.data(), links, int(p.chain.size()), l0.width, l0.height);
}

template <class Slot>
Pipeline::Lookup Pipeline::batched(const BoundTexture& t, const PerspectiveNumerators& n, int x,
                                   int y, const StageSample& s, Slot& slot,
                                   const Moved* moved) const {
    Lookup l;
    l.persp = s.persp;
    SampleResult& r = place(slot, s.lod, s.addr, s.tri);
    address_.complete(t.address, r.addr.fine, s.fine_frac, r.addr.fine.level);
    if (t.address.filter == Filter::Trilinear)
        address_.complete(t.address, r.addr.coarse, s.coarse_frac, r.addr.fine.level);
    if (options_.goldens) add_goldens(t, n, x, y, l, r, moved);
    return l;
}

void Pipeline::add_goldens(const BoundTexture& t, const PerspectiveNumerators& n, int x, int y,
                           Lookup& l, SampleResult& r, const Moved* moved) const {
    l.persp_local = perspective_golden_local(t.persp, n);
    l.persp_e2e = perspective_golden_exact(t.persp, x, y);
    r.color_local = t.local_filter(*t.image, t.binding.border, r.addr, r.lod.gamma);
    r.lambda_local =
        lod_golden_local(t.lod, LodIn{l.persp.w_mant, l.persp.w_exp, x, y}, scene_.hardware).lambda;

    // End to end: exact plane → exact λ (by the formula the configuration selects) → double
    // address and blend.
    r.study = lod_study(t.study, view_, x, y);
    const double unbiased = scene_.hardware.lod_distance ? r.study.paper_exact_d : r.study.paper_z;
    const LodGolden g = lod_select(t.lod, unbiased);
    const PerspectiveGolden& e2e = l.persp_e2e;
    // The chain's golden offsets move the exact coordinates (unrounded, unsaturated).
    const double ue = moved ? e2e.u + moved->e2e[0] : e2e.u;
    const double ve = moved ? e2e.v + moved->e2e[1] : e2e.v;
    r.lambda_e2e = g.lambda;
    r.color_e2e = golden_level(t, ue, ve, g.fine);
    if (g.coarse != g.fine && g.gamma > 0) {
        const auto c = golden_level(t, ue, ve, g.coarse);
        for (int k = 0; k < 4; ++k) r.color_e2e[k] += g.gamma * (c[k] - r.color_e2e[k]);
    }
}

int Pipeline::visible_plane(const std::vector<PerspectiveNumerators>& rows, int k) const {
    // One plane: divide() flags kBehindEye exactly when N_w ≤ 0, so no division is needed.
    if (only_plane_ >= 0) {
        const PlaneSetup& p = planes_[std::size_t(only_plane_)];
        return rows[p.rows].n[2] + std::int64_t(k) * p.persp.a[2] > 0 ? only_plane_ : -1;
    }
    int object = -1;
    PerspectiveOut best;
    for (std::size_t i = 0; i < planes_.size(); ++i) {
        const PlaneSetup& plane = planes_[i];
        if (plane.free_form) continue;
        const PerspectiveOut p =
            persp_.divide(plane.persp, PerspectiveUnit::ahead(plane.persp, rows[plane.rows], k));
        if (!p.valid()) continue;
        if (object < 0 || nearer(p, best)) {
            object = int(i);
            best = p;
        }
    }
    return object;
}

void Pipeline::reset(PixelResult& px, int x, int y) const {
    px.x = x;
    px.y = y;
    px.object = -1;
    px.persp = {};
    // Each cleared on its own: `a = b = {}` copies b back into a, a load that waits for b's
    // stores to reach a line that is not yet in the cache (a stall on every pixel).
    px.persp_local = {};
    px.persp_e2e = {};
    px.chain_count = 0;
    px.texture.reset();
    px.contour.reset();
    px.freeform.reset();
    px.volume.reset();
    px.color = scene_.background;
    px.color_e2e = to_double(scene_.background);
}

template <class RowsAt, class LookupOf>
void Pipeline::compose(PixelResult& px, int object, RowsAt rows_at, LookupOf lookup) const {
    const PlaneSetup& plane = planes_[std::size_t(object)];
    px.color = plane.color;
    px.color_e2e = to_double(plane.color);
    // The first lookup's perspective values are the pixel's; without one, the plane's (s, t).
    bool reported = false;
    const auto report = [&](const Lookup& l) {
        if (reported) return;
        px.persp = l.persp;
        px.persp_local = l.persp_local;
        px.persp_e2e = l.persp_e2e;
        reported = true;
    };
    if (plane.texture) {
        // The chain first: its links' samples give the offsets the texture is read with.
        Moved moved;
        const bool chained = !plane.chain.empty();
        if (chained) {
            px.chain_count = int(plane.chain.size());
            for (std::size_t k = 0; k < plane.chain.size(); ++k) {
                ChainLookup& c = px.chain[k];
                const Lookup l = lookup(plane.chain[k], c.sample, nullptr);
                c.persp = l.persp;
                c.persp_local = l.persp_local;
                c.persp_e2e = l.persp_e2e;
            }
            const MipLevel& l0 = plane.texture->chain->levels[0];
            set_chain_offsets(plane.links.data(), l0.width, l0.height, options_.goldens, px);
            moved = {px.offset, px.offset_e2e};
        }
        report(lookup(*plane.texture, px.texture, chained ? &moved : nullptr));
        const SampleResult& r = *px.texture;
        if (chained) {
            px.moved_u = offset_coord(px.persp.u, moved.offset.du);
            px.moved_v = offset_coord(px.persp.v, moved.offset.dv);
        }
        px.color = r.tri.color;
        px.color_e2e = r.color_e2e;
    }
    if (plane.shape) {
        const ContourBinding& cb = *scene_.objects[std::size_t(object)].contour;
        ContourResult& c = px.contour.emplace();
        report(lookup(*plane.shape, c.shape, nullptr));
        Rgba8 in = cb.inside.color, out = cb.outside.color;
        std::array<double, 4> in_e2e = to_double(in), out_e2e = to_double(out);
        if (plane.inside) {
            lookup(*plane.inside, c.inside, nullptr);
            c.inside_textured = true;
            in = c.inside.tri.color;
            in_e2e = c.inside.color_e2e;
        }
        if (plane.outside) {
            lookup(*plane.outside, c.outside, nullptr);
            c.outside_textured = true;
            out = c.outside.tri.color;
            out_e2e = c.outside.color_e2e;
        }
        if (scene_.effects.contour) {
            // The contour stage's λ (contour.rule): the paper's λ, or λ − 1 (contour.hpp).
            const Blend t = c.shape.tri.unrounded[3];
            const Lambda ps = log2_ps(c.shape.lod.lambda);
            c.out = contour_->compute(t, ps, in, out);
            px.color = c.out.color;
            if (options_.goldens) {
                const double td = t.to_double() / 256.0, ld = ps.to_double();
                c.t_local = contour_golden_shift_add(td, ld, contour_->gamma_reading());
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
    }
    if (reported) return;
    const PerspectiveNumerators& n = rows_at(plane.rows);
    px.persp = persp_.divide(plane.persp, n);
    if (options_.goldens) {
        px.persp_local = perspective_golden_local(plane.persp, n);
        px.persp_e2e = perspective_golden_exact(plane.persp, px.x, px.y);
    }
}

PixelResult Pipeline::evaluate(int x, int y, const std::vector<PerspectiveNumerators>& rows) const {
    PixelResult px;
    reset(px, x, y);
    px.object = visible_plane(rows, 0);
    // A free form nearer than the visible plane (or with no plane) takes the pixel.
    if (freeform_ && freeform_->evaluate(x, y, px, options_.goldens)) return px;
    if (px.object < 0) return px;
    compose(
        px, px.object, [&](std::size_t set) -> const PerspectiveNumerators& { return rows[set]; },
        [&](const BoundTexture& t, auto& slot, const Moved* moved) {
            return sample(t, rows[t.rows], x, y, slot, moved);
        });
    return px;
}

void Pipeline::evaluate_span(int x0, int y, int count, PixelResult* out) const {
    std::vector<PerspectiveNumerators> rows = start_row(x0, y);
    // Per batch: each pixel's visible plane (or a nearer free form, which fills the pixel),
    // then plane by plane each binding's lookups over that plane's pixels at once
    // (FastSampler::stage_batch; a texture's chain links before it, their offsets its input),
    // then each pixel composed as evaluate() composes it.
    constexpr int kBatch = FastSampler::kBatch;
    constexpr std::size_t kB = std::size_t(kBatch);
    constexpr std::size_t kSlots = 4 + kMaxChainLinks; // chain links, texture, shape, in, out
    struct Scratch {
        std::array<int, kB> pixel{}, xs{};
        std::array<std::int64_t, kB> u{}, v{}, w{}, du{}, dv{};
        std::array<std::array<StageSample, kB>, kSlots> stages;
    };
    // Per thread, made once: the batches' stage outputs are 150 KB, and every span (a row,
    // or less) would otherwise clear them again.
    static thread_local Scratch sc;
    for (int base = 0; base < count; base += kBatch) {
        const int m = std::min(kBatch, count - base);
        for (int k = 0; k < m; ++k) {
            PixelResult& px = out[base + k];
            reset(px, x0 + base + k, y);
            px.object = visible_plane(rows, k);
            if (freeform_) freeform_->evaluate(px.x, y, px, options_.goldens);
        }
        for (std::size_t p = 0; p < planes_.size(); ++p) {
            const PlaneSetup& plane = planes_[p];
            if (plane.free_form) continue; // its pixels are filled
            int seen = 0;
            for (int k = 0; k < m; ++k)
                if (out[base + k].object == int(p)) sc.pixel[std::size_t(seen++)] = k;
            if (seen == 0) continue;
            // The bindings in lookup order; slot s's stage outputs are sc.stages[s].
            std::array<const BoundTexture*, kSlots> slots{};
            std::size_t used = 0;
            for (const BoundTexture& c : plane.chain) slots[used++] = &c;
            const std::size_t texture_slot = used;
            for (const std::optional<BoundTexture>* t :
                 {&plane.texture, &plane.shape, &plane.inside, &plane.outside})
                slots[used++] = *t ? &**t : nullptr;
            for (std::size_t s = 0; s < used; ++s) {
                if (!slots[s]) continue;
                const BoundTexture& b = *slots[s];
                for (int c = 0; c < seen; ++c) {
                    const int k = sc.pixel[std::size_t(c)];
                    const PerspectiveNumerators n =
                        PerspectiveUnit::ahead(b.persp, rows[b.rows], k);
                    sc.u[std::size_t(c)] = n.n[0];
                    sc.v[std::size_t(c)] = n.n[1];
                    sc.w[std::size_t(c)] = n.n[2];
                    sc.xs[std::size_t(c)] = x0 + base + k;
                }
                FastSampler::Numerators nums;
                nums.u = sc.u.data();
                nums.v = sc.v.data();
                nums.w = sc.w.data();
                if (s == texture_slot && texture_slot > 0) {
                    chain_offsets(
                        plane, seen,
                        [&](std::size_t l, std::size_t c) { return sc.stages[l][c].tri.color; },
                        sc.du.data(), sc.dv.data());
                    nums.du = sc.du.data();
                    nums.dv = sc.dv.data();
                }
                b.fast->stage_batch(nums, sc.xs.data(), y, seen, sc.stages[s].data());
            }
            for (int c = 0; c < seen; ++c) {
                const int k = sc.pixel[std::size_t(c)];
                const auto rows_at = [&](std::size_t set) {
                    return PerspectiveUnit::ahead(*row_sets_[set], rows[set], k);
                };
                const auto lookup = [&](const BoundTexture& t, auto& slot, const Moved* moved) {
                    std::size_t s = 0;
                    while (slots[s] != &t) ++s;
                    // The numerators only the goldens read (the batch divided already).
                    const PerspectiveNumerators n =
                        options_.goldens ? rows_at(t.rows) : PerspectiveNumerators{};
                    return batched(t, n, x0 + base + k, y, sc.stages[s][std::size_t(c)], slot,
                                   moved);
                };
                compose(out[base + k], int(p), rows_at, lookup);
            }
        }
        step_row(rows, m);
    }
}

} // namespace texsim
