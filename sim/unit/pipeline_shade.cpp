// The functional model's colour path (Pipeline::shade, shade_span): the visible plane and its
// lookups through the FastSamplers, the contour stage on the shape's lookup.
#include <algorithm>

#include "unit/freeform.hpp"
#include "unit/pipeline.hpp"

namespace texsim {

Rgba8 Pipeline::shade(int x, int y, const std::vector<PerspectiveNumerators>& rows) const {
    const int object = visible_plane(rows, 0);
    if (freeform_) { // a nearer free form takes the pixel: its bit-exact path alone
        PixelResult px;
        reset(px, x, y);
        px.object = object;
        if (freeform_->evaluate(x, y, px, false)) return px.color;
    }
    if (object < 0) return scene_.background;
    const PlaneSetup& plane = planes_[std::size_t(object)];
    const auto lookup = [&](const BoundTexture& t, const ChainOffset* moved = nullptr) {
        return t.fast->sample(rows[t.rows], x, y, moved);
    };
    // A contour decides the colour alone (evaluate() also looks the plane's texture up).
    if (!plane.shape) {
        if (!plane.texture) return plane.color;
        if (plane.chain.empty()) return lookup(*plane.texture).color;
        std::array<Rgba8, kMaxChainLinks> links{};
        for (std::size_t k = 0; k < plane.chain.size(); ++k)
            links[k] = lookup(plane.chain[k]).color;
        const ChainOffset moved = chain_offset_of(plane, links.data());
        return lookup(*plane.texture, &moved).color;
    }
    const ContourBinding& cb = *scene_.objects[std::size_t(object)].contour;
    const Rgba8 in = plane.inside ? lookup(*plane.inside).color : cb.inside.color;
    if (!scene_.effects.contour) return in;
    const Rgba8 out = plane.outside ? lookup(*plane.outside).color : cb.outside.color;
    const FastSample s = lookup(*plane.shape);
    return contour_color(s.t_unrounded, s.lambda, in, out);
}

bool Pipeline::lookups(int x, int y, const std::vector<PerspectiveNumerators>& rows,
                       PixelLookups& out) const {
    if (freeform_) return false;
    out.object = visible_plane(rows, 0);
    out.count = 0;
    if (out.object < 0) return true;
    const PlaneSetup& plane = planes_[std::size_t(out.object)];
    // The texture's chain links first (their colours move the texture's coordinates); the
    // memory description lists the texture first, then its links, as evaluate() makes them.
    std::array<FastSample, kMaxChainLinks> links;
    std::array<Rgba8, kMaxChainLinks> colours{};
    for (std::size_t k = 0; k < plane.chain.size(); ++k) {
        const BoundTexture& b = plane.chain[k];
        links[k] = b.fast->sample(rows[b.rows], x, y);
        colours[k] = links[k].color;
    }
    const auto add = [&](const BoundTexture& b, const FastSample& s) {
        out.chain[std::size_t(out.count)] = b.chain;
        out.sample[std::size_t(out.count)] = s;
        ++out.count;
    };
    if (plane.texture) {
        const BoundTexture& b = *plane.texture;
        ChainOffset moved;
        if (!plane.chain.empty()) moved = chain_offset_of(plane, colours.data());
        add(b, b.fast->sample(rows[b.rows], x, y, plane.chain.empty() ? nullptr : &moved));
        for (std::size_t k = 0; k < plane.chain.size(); ++k) add(plane.chain[k], links[k]);
    }
    for (const std::optional<BoundTexture>* t : {&plane.shape, &plane.inside, &plane.outside})
        if (*t) add(**t, (*t)->fast->sample(rows[(*t)->rows], x, y));
    return true;
}

bool Pipeline::lookups_span(int x0, int y, int count, PixelLookups* out,
                            FastSampler::Outputs outputs) const {
    if (freeform_) return false;
    std::vector<PerspectiveNumerators> rows = start_row(x0, y);
    if (planes_.size() != 1) {
        for (int k = 0; k < count; ++k, step_row(rows)) lookups(x0 + k, y, rows, out[k]);
        return true;
    }
    // One plane: visible where its N_w > 0; each binding's lookups batched over the visible
    // pixels, in evaluate()'s order (texture, shape, inside, outside).
    constexpr int kBatch = FastSampler::kBatch;
    const PlaneSetup& plane = planes_[0];
    std::array<PerspectiveNumerators, kBatch> n;
    std::array<int, kBatch> pixel{}, xs{};
    std::array<FastSample, kBatch> samples;
    std::array<std::array<FastSample, kBatch>, kMaxChainLinks> links;
    std::array<std::int64_t, kBatch> du{}, dv{};
    for (int base = 0; base < count; base += kBatch) {
        const int m = std::min(kBatch, count - base);
        int seen = 0;
        for (int k = 0; k < m; ++k) {
            PixelLookups& o = out[base + k];
            o.count = 0;
            o.object = rows[plane.rows].n[2] + std::int64_t(k) * plane.persp.a[2] > 0 ? 0 : -1;
            if (o.object == 0) pixel[std::size_t(seen++)] = k;
        }
        const auto batch = [&](const BoundTexture& b, FastSample* into, FastSampler::Outputs what,
                               bool moved) {
            for (int c = 0; c < seen; ++c) {
                const int k = pixel[std::size_t(c)];
                n[std::size_t(c)] = PerspectiveUnit::ahead(b.persp, rows[b.rows], k);
                xs[std::size_t(c)] = x0 + base + k;
            }
            b.fast->sample_batch(n.data(), xs.data(), y, seen, into, what,
                                 moved ? du.data() : nullptr, moved ? dv.data() : nullptr);
        };
        const auto add = [&](const BoundTexture& b, const FastSample* from) {
            for (int c = 0; c < seen; ++c) {
                PixelLookups& o = out[base + pixel[std::size_t(c)]];
                o.chain[std::size_t(o.count)] = b.chain;
                o.sample[std::size_t(o.count)] = from[c];
                ++o.count;
            }
        };
        if (seen > 0 && plane.texture) {
            // The chain's links with their colours (the offsets need them), then the texture.
            const std::size_t chained = plane.chain.size();
            for (std::size_t l = 0; l < chained; ++l)
                batch(plane.chain[l], links[l].data(), FastSampler::Outputs::All, false);
            if (chained > 0)
                chain_offsets(
                    plane, seen, [&](std::size_t l, std::size_t c) { return links[l][c].color; },
                    du.data(), dv.data());
            batch(*plane.texture, samples.data(), outputs, chained > 0);
            add(*plane.texture, samples.data());
            for (std::size_t l = 0; l < chained; ++l) add(plane.chain[l], links[l].data());
        }
        for (const std::optional<BoundTexture>* t : {&plane.shape, &plane.inside, &plane.outside}) {
            if (!*t || seen == 0) continue;
            batch(**t, samples.data(), outputs, false);
            add(**t, samples.data());
        }
        step_row(rows, m);
    }
    return true;
}

Rgba8 Pipeline::contour_color(std::uint16_t t_unrounded, std::int32_t lambda, const Rgba8& in,
                              const Rgba8& out) const {
    // As in evaluate(): T with guard bits, λ less the filter-diameter factor.
    return contour_
        ->compute(Blend::from_raw(t_unrounded), log2_ps(Lambda::from_raw(lambda)), in, out)
        .color;
}

void Pipeline::shade_span(int x0, int y, int count, Rgba8* out) const {
    std::vector<PerspectiveNumerators> rows = start_row(x0, y);
    constexpr int kBatch = FastSampler::kBatch;
    constexpr std::size_t kB = std::size_t(kBatch);
    const std::size_t sets = row_sets_.size();
    // A batch's accumulators where they are needed as arrays: [set][u, v, w][pixel] (not on
    // the one-plane path's whole batches, which make them from N and a).
    std::vector<std::int64_t> acc;
    const auto row = [&](std::size_t set, int r) {
        return acc.data() + (set * 3 + std::size_t(r)) * kB;
    };
    std::array<int, kBatch> object{}, pixel{}, xs{};
    std::array<std::int64_t, 3 * kB> subset{};
    std::array<Rgba8, kBatch> inside{}, outside{}, shape{};
    std::array<std::uint16_t, kBatch> shape_t{};
    std::array<std::int32_t, kBatch> shape_lambda{};
    std::array<std::array<Rgba8, kBatch>, kMaxChainLinks> link_colours{};
    std::array<std::int64_t, kBatch> du{}, dv{};
    const bool one_plane = planes_.size() == 1;
    // One textured plane: where N_w > 0 at both ends of a batch it is > 0 on all of it (N_w is
    // affine along the row), and the lookups write the colours in place.
    const bool direct = one_plane && !freeform_ && planes_[0].texture && !planes_[0].shape &&
                        planes_[0].chain.empty();
    std::array<int, kBatch> columns{};
    for (int base = 0; base < count; base += kBatch) {
        const int m = std::min(kBatch, count - base);
        if (direct) {
            const std::int64_t w = rows[planes_[0].rows].n[2], a = planes_[0].persp.a[2];
            if (w > 0 && w + std::int64_t(m - 1) * a > 0) {
                const BoundTexture& t = *planes_[0].texture;
                FastSampler::Numerators n;
                n.affine = true;
                n.start = rows[t.rows].n;
                n.step = t.persp.a;
                for (int k = 0; k < m; ++k) columns[std::size_t(k)] = x0 + base + k;
                t.fast->colour_batch(n, columns.data(), y, m, {out + base});
                step_row(rows, m);
                continue;
            }
            if (w <= 0 && w + std::int64_t(m - 1) * a <= 0) { // the whole batch is background
                std::fill(out + base, out + base + m, scene_.background);
                step_row(rows, m);
                continue;
            }
        }
        // Pixel base + k's accumulators are N + k·a, the value k forward differences
        // (PerspectiveUnit::step_x) give.
        const auto fill = [&](std::size_t set, int r) {
            std::int64_t* dst = row(set, r);
            const std::int64_t n = rows[set].n[std::size_t(r)];
            const std::int64_t a = row_sets_[set]->a[std::size_t(r)];
            for (int k = 0; k < m; ++k) dst[k] = n + std::int64_t(k) * a;
        };
        if (acc.empty()) acc.resize(sets * 3 * kB);
        for (int k = 0; k < m; ++k) object[std::size_t(k)] = visible_plane(rows, k);
        for (int k = 0; k < m; ++k)
            out[base + k] = object[std::size_t(k)] < 0
                                ? scene_.background
                                : planes_[std::size_t(object[std::size_t(k)])].color;
        // A nearer free form takes the pixel, through its bit-exact path alone.
        if (freeform_) {
            static thread_local PixelResult px;
            for (int k = 0; k < m; ++k) {
                reset(px, x0 + base + k, y);
                px.object = object[std::size_t(k)];
                if (!freeform_->evaluate(px.x, y, px, false)) continue;
                out[base + k] = px.color;
                object[std::size_t(k)] = -1; // no plane's lookups
            }
        }
        for (std::size_t p = 0; p < planes_.size(); ++p) {
            const PlaneSetup& plane = planes_[p];
            if (plane.free_form || (!plane.texture && !plane.shape)) continue;
            int seen = 0; // the batch's pixels that see plane p
            for (int k = 0; k < m; ++k)
                if (object[std::size_t(k)] == int(p)) pixel[std::size_t(seen++)] = k;
            if (seen == 0) continue;
            const bool all = seen == m;
            for (int c = 0; c < seen; ++c) xs[std::size_t(c)] = x0 + base + pixel[std::size_t(c)];
            const auto lookups = [&](const BoundTexture& t, const FastSampler::Results& result,
                                     bool moved = false) {
                FastSampler::Numerators n;
                if (moved) {
                    n.du = du.data();
                    n.dv = dv.data();
                }
                if (all) {
                    n.affine = true;
                    n.start = rows[t.rows].n;
                    n.step = t.persp.a;
                } else {
                    // The subset, packed.
                    for (int r = 0; r < 3; ++r) {
                        fill(t.rows, r);
                        for (int c = 0; c < seen; ++c)
                            subset[std::size_t(r) * kB + std::size_t(c)] =
                                row(t.rows, r)[pixel[std::size_t(c)]];
                    }
                    n.u = subset.data();
                    n.v = subset.data() + kB;
                    n.w = subset.data() + 2 * kB;
                }
                t.fast->colour_batch(n, xs.data(), y, seen, result);
            };
            if (!plane.shape) {
                // The chain's links, then the texture at the coordinates they move.
                const std::size_t chained = plane.chain.size();
                for (std::size_t l = 0; l < chained; ++l)
                    lookups(plane.chain[l], {link_colours[l].data()});
                if (chained > 0)
                    chain_offsets(
                        plane, seen,
                        [&](std::size_t l, std::size_t c) { return link_colours[l][c]; }, du.data(),
                        dv.data());
                if (all) {
                    lookups(*plane.texture, {out + base}, chained > 0);
                    continue;
                }
                lookups(*plane.texture, {inside.data()}, chained > 0);
                for (int c = 0; c < seen; ++c)
                    out[base + pixel[std::size_t(c)]] = inside[std::size_t(c)];
                continue;
            }
            const ContourBinding& cb = *scene_.objects[p].contour;
            const bool contour = scene_.effects.contour;
            if (plane.inside)
                lookups(*plane.inside, {inside.data()});
            else
                std::fill_n(inside.begin(), seen, cb.inside.color);
            Rgba8* colors = inside.data();
            if (contour) {
                if (plane.outside)
                    lookups(*plane.outside, {outside.data()});
                else
                    std::fill_n(outside.begin(), seen, cb.outside.color);
                lookups(*plane.shape, {shape.data(), shape_t.data(), shape_lambda.data()});
                colors = all ? out + base : shape.data(); // the shape's own colour is not used
                for (int c = 0; c < seen; ++c)
                    shape_lambda[std::size_t(c)] =
                        std::int32_t(log2_ps(Lambda::from_raw(shape_lambda[std::size_t(c)])).raw());
                contour_->colour_batch(shape_t.data(), shape_lambda.data(), inside.data(),
                                       outside.data(), seen, colors);
            }
            if (colors != out + base)
                for (int c = 0; c < seen; ++c)
                    out[base + pixel[std::size_t(c)]] = colors[std::size_t(c)];
        }
        step_row(rows, m);
    }
}

} // namespace texsim
