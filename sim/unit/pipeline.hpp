// The functional model of the texture unit for a scene, composed once from what the scene uses,
// and the per-pixel evaluation of the bit-exact stages beside their golden models.
//
// A pixel runs: perspective → (for each texture the visible object samples) LOD → address →
// texel fetch → trilinear → (contour objects) contour and the two-layer blend. Every stage's
// outputs, the stage-local golden (the same inputs in double) and the end-to-end golden (the
// golden chain from the exact plane) are kept in a PixelResult for the testbench's sinks:
// statistics, EXR channels, traces.
//
// Composition (SPEC §1): a Pipeline holds only the units its scene uses — no contour unit
// without a contour binding (and effects.contour), a filter function per binding bound at
// setup (nearest, bilinear or trilinear; never a per-pixel switch on the mode), and the goldens
// only when PipelineOptions::goldens asks for them (the functional model alone for the timing
// model and the benchmark). stage_names() lists what was built.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "texsim/address.hpp"
#include "texsim/chain.hpp"
#include "texsim/config.hpp"
#include "texsim/contour.hpp"
#include "texsim/fetch.hpp"
#include "texsim/lod.hpp"
#include "texsim/perspective.hpp"
#include "texsim/scene.hpp"
#include "texsim/texture.hpp"
#include "texsim/trilinear.hpp"
#include "texsim/view.hpp"
#include "unit/fast_sampler.hpp"
#include "unit/freeform_result.hpp"
#include "unit/volume_path.hpp"

namespace texsim {

// One texture lookup of a pixel: the bit-exact stages and both goldens.
struct SampleResult {
    SampleResult() = default;
    // The bit-exact stages' outputs, the goldens 0 (add_goldens fills them when asked): a
    // lookup's result written once, not cleared and then overwritten.
    SampleResult(const LodOut& l, const AddressOut& a, const TrilinearOut& t)
        : lod(l), addr(a), tri(t) {}
    LodOut lod;
    AddressOut addr;
    TrilinearOut tri;
    double lambda_local = 0;             // stage-local golden λ (same inputs)
    std::array<double, 4> color_local{}; // stage-local golden blend (same texels and weights)
    double lambda_e2e = 0;               // end-to-end golden λ (exact plane)
    LodStudy study;                      // the three diameters, unclamped (docs/stage_lod.md)
    std::array<double, 4> color_e2e{};   // end-to-end golden colour
};

struct ContourResult {
    SampleResult shape, inside, outside;
    bool inside_textured = false, outside_textured = false;
    ContourOut out;
    double t_local = 0; // stage-local golden T (shift-add in double, same t and λ)
    double t_exact = 0; // the exact division, same t and λ
    double t_e2e = 0;   // exact division on the end-to-end golden t and λ
};

// A lookup of a 2D chain's link (texsim/chain.hpp): its own perspective values and stages.
struct ChainLookup {
    PerspectiveOut persp;
    PerspectiveGolden persp_local, persp_e2e;
    SampleResult sample;
};

// Laid out by how often a pixel writes a member: reset() and compose() of a textured plane's
// pixel write only the first ~10 cache lines (the scalars, perspective values, colours and the
// texture's lookup with its std::optional flag); the big, rarely engaged members (a contour, a
// free form, volume features, the chain's links) come last. Only the layout is chosen for
// speed: every field means the same, whatever the order.
struct PixelResult {
    int x = 0, y = 0;
    int object = -1;     // visible object, −1 = background
    int chain_count = 0; // the texture's chain: its links' lookups chain[0, chain_count)
    Rgba8 color{};
    PerspectiveOut persp;
    PerspectiveGolden persp_local, persp_e2e;
    std::array<double, 4> color_e2e{}; // end-to-end golden final colour, 0 … 255
    std::optional<SampleResult> texture;
    std::optional<ContourResult> contour;
    std::optional<FreeformResult> freeform; // a free form is visible (persp is then unused)
    std::optional<VolumePixel> volume;      // its volume features (volume_path.hpp), if it has any
    // The chain's links' lookups [0, chain_count), the offsets they give and the coordinates
    // the texture's address stage reads (persp.u + du, persp.v + dv, saturated).
    std::array<ChainLookup, kMaxChainLinks> chain;
    ChainOffset offset;
    TexCoord moved_u, moved_v;
    std::array<double, 2> offset_local{}; // the offsets in double from the same 8-bit samples
    std::array<double, 2> offset_e2e{};   // from the links' end-to-end goldens, texels
};

// A texture's chain from its links' lookups px.chain[0 … px.chain_count): px.offset and, with
// goldens, px.offset_local and px.offset_e2e (texsim/chain.hpp), for a texture of w × h texels.
void set_chain_offsets(const ChainLink* links, int width, int height, bool goldens,
                       PixelResult& px);

struct BoundTexture;

// The texture lookups of one pixel as evaluate() makes them (the plane's texture, then a
// contour's shape, inside and outside, those that exist), with their footprints: what the
// timing model asks of the memory, from the fast path.
struct PixelLookups {
    int object = -1; // visible plane, −1 = background
    int count = 0;
    // The texture, its chain's links, the contour's shape, inside, outside: those that exist.
    static constexpr std::size_t kMax = 4 + kMaxChainLinks;
    std::array<const MipChain*, kMax> chain{};
    std::array<FastSample, kMax> sample{};
};

// The filter of one binding (nearest, bilinear or trilinear), bound when the pipeline is
// built: fetches the texels at the addresses `a` emitted from the texture's image (`border`
// where the address says so) and blends them (γ: the coarse level's weight).
using FilterFn = TrilinearOut (*)(const TrilinearUnit& unit, const TextureImage& image,
                                  const Rgba8& border, const AddressOut& a, LodWeight gamma);
// Its stage-local golden: the same texels and weights blended in double.
using LocalFilterFn = std::array<double, 4> (*)(const TextureImage& image, const Rgba8& border,
                                                const AddressOut& a, LodWeight gamma);
FilterFn filter_function(Filter f);
LocalFilterFn local_filter_function(Filter f);

// A texture binding resolved when the pipeline is built. Each has its own perspective rows:
// u, v are in level-0 texels of this texture.
struct BoundTexture {
    const Object* plane = nullptr;
    const MipChain* chain = nullptr;
    const TextureImage* image = nullptr; // the chain's, in address.layout
    TextureBinding binding;
    PerspectiveSetup persp;
    AddressSetup address;
    LodSetup lod;
    LodStudyPlane study;       // the end-to-end golden's plane (lod_study)
    FilterFn filter = nullptr; // from binding.filter
    LocalFilterFn local_filter = nullptr;
    std::size_t rows = 0;            // index of its accumulators in the pipeline's row set
    std::optional<FastSampler> fast; // the same lookup's colour path (shade())
};

struct PlaneSetup {
    bool free_form = false; // a free form's slot (freeform.hpp traces it): no plane rows
    PerspectiveSetup persp; // in units of the plane's (s, t): decides visibility
    std::size_t rows = 0;
    std::optional<BoundTexture> texture;
    // Its chain: the links' textures, bound to the same plane, in order, and how each one's
    // sample moves `texture`'s coordinates (links[k] for chain[k], as chain_offset reads them).
    std::vector<BoundTexture> chain;
    std::array<ChainLink, kMaxChainLinks> links{};
    std::optional<BoundTexture> shape, inside, outside; // contour
    Rgba8 color{};
};

// What the pipeline computes per pixel, fixed when it is built.
struct PipelineOptions {
    // The stage-local and end-to-end goldens beside the bit-exact stages (error statistics,
    // err.* / e2e.* / study.* channels). Off: the bit-exact functional model alone; the golden
    // fields of PixelResult stay 0 and every bit-exact field is unchanged (traces identical).
    bool goldens = true;
};

class FreeformPath;

class Pipeline {
public:
    explicit Pipeline(const Scene& scene, PipelineOptions options = {});
    ~Pipeline();
    Pipeline(const Pipeline&) = delete; // holds pointers into itself
    Pipeline& operator=(const Pipeline&) = delete;

    const Scene& scene() const { return scene_; }
    const View& view() const { return view_; }
    const std::vector<PlaneSetup>& planes() const { return planes_; }
    const std::vector<MipChain>& textures() const { return chains_; }
    const std::vector<TextureImage>& images() const { return images_; }
    bool has_contour() const { return has_contour_; }
    const PipelineOptions& options() const { return options_; }
    // The units built for this scene, in pipeline order: "perspective" when there is a plane,
    // "hit" and "mapping" when there are free forms, "lod", "address", "fetch", "filter" when
    // some object is textured, "volume" (3D textures, chains, Phong) and "march" when the free
    // forms use them, "contour" when has_contour().
    std::vector<std::string> stage_names() const;
    // The filter modes the bindings use (each once, in the order nearest, bilinear, trilinear).
    std::vector<Filter> filters() const;
    // The free-form path, composed when the scene has free forms (else null).
    const FreeformPath* freeform() const { return freeform_.get(); }

    // Evaluates pixel (x, y); `rows` are the accumulators of every perspective row set at
    // this pixel, advanced by the caller with forward differences along the scanline.
    PixelResult evaluate(int x, int y, const std::vector<PerspectiveNumerators>& rows) const;
    // The same for pixels x0 … x0 + count − 1 of scanline y into out[0 … count − 1]: each
    // binding's stages over batches of pixels (FastSampler::stage_batch), the goldens and the
    // contour stage per pixel; equal to evaluate() field for field (tests/test_composed.cpp).
    void evaluate_span(int x0, int y, int count, PixelResult* out) const;
    // Starts a scanline: the accumulators at (x0, y).
    std::vector<PerspectiveNumerators> start_row(int x0, int y) const;
    // The functional fast path: the bit-exact final colour of pixel (x, y) alone, through the
    // same lane code as evaluate() but without a PixelResult, goldens, or the values only the sinks
    // read (and without dividing for visibility when the scene has one plane). Always equal to
    // evaluate(x, y, rows).color (tests/test_composed.cpp).
    Rgba8 shade(int x, int y, const std::vector<PerspectiveNumerators>& rows) const;
    // The fast path over a span of scanline y: out[k] = shade(x0 + k, y, …) for 0 ≤ k < count,
    // with each binding's lookups made in batches (FastSampler::colour_batch) and the contour
    // stage on a batch at once (ContourUnit::colour_batch).
    void shade_span(int x0, int y, int count, Rgba8* out) const;
    // The lookups of pixel (x, y) through the fast path, for a scene without free forms
    // (false when it has them: their pixels take evaluate()).
    bool lookups(int x, int y, const std::vector<PerspectiveNumerators>& rows,
                 PixelLookups& out) const;
    // The same for pixels x0 … x0 + count − 1 of scanline y into out[0 … count − 1], each
    // binding's lookups made in batches (FastSampler::sample_batch); false with free forms.
    // With FastSampler::Outputs::Footprints the samples need hold only λ and the footprints.
    bool lookups_span(int x0, int y, int count, PixelLookups* out,
                      FastSampler::Outputs outputs = FastSampler::Outputs::All) const;
    void step_row(std::vector<PerspectiveNumerators>& rows) const;
    // k steps of step_row at once.
    void step_row(std::vector<PerspectiveNumerators>& rows, int k) const;
    // The contour stage's log2 Ps from the shape lookup's λ: λ without the filter-diameter
    // factor (saturated into Lambda), so that an edge stays 1.5 pixels wide rather than 3.
    Lambda log2_ps(Lambda lambda) const { return lambda - footprint_levels_; }

private:
    // The visible plane (nearest in front of the eye, −1 = none) at pixel k of a span whose
    // first pixel's accumulators are `rows` (the one visibility test of every path).
    int visible_plane(const std::vector<PerspectiveNumerators>& rows, int k) const;
    // What a lookup gives compose() beside its SampleResult (written in place): its
    // perspective outputs and, with goldens, their goldens.
    struct Lookup {
        PerspectiveOut persp;
        PerspectiveGolden persp_local, persp_e2e;
    };
    // What a texture's chain does to its lookup: the offsets its address stage reads with, and
    // the end-to-end golden's (texels).
    struct Moved {
        ChainOffset offset;
        std::array<double, 2> e2e{};
    };
    // A lookup through the units (numerators n), or from a batch's stage outputs `s` (whose
    // batch was given the same offsets; n is then read by the goldens only), its SampleResult
    // made in `slot` (an std::optional<SampleResult> or a SampleResult, pipeline.cpp's
    // place()); `moved` null for a binding without a chain.
    template <class Slot>
    Lookup sample(const BoundTexture& t, const PerspectiveNumerators& n, int x, int y, Slot& slot,
                  const Moved* moved) const;
    template <class Slot>
    Lookup batched(const BoundTexture& t, const PerspectiveNumerators& n, int x, int y,
                   const StageSample& s, Slot& slot, const Moved* moved) const;
    void add_goldens(const BoundTexture& t, const PerspectiveNumerators& n, int x, int y, Lookup& l,
                     SampleResult& r, const Moved* moved) const;
    // The offsets of plane p's chain from its links' colours (links[k]: link k's sample).
    ChainOffset chain_offset_of(const PlaneSetup& p, const Rgba8* links) const;
    // The same for a batch's pixels c < count, link l's colour colour(l, c): raw TexCoord
    // offsets into du[c], dv[c] (what FastSampler::Numerators takes).
    template <class ColourOf>
    void chain_offsets(const PlaneSetup& p, int count, ColourOf colour, std::int64_t* du,
                       std::int64_t* dv) const {
        for (int c = 0; c < count; ++c) {
            std::array<Rgba8, kMaxChainLinks> links{};
            for (std::size_t l = 0; l < p.chain.size(); ++l) links[l] = colour(l, std::size_t(c));
            const ChainOffset o = chain_offset_of(p, links.data());
            du[c] = o.du.raw();
            dv[c] = o.dv.raw();
        }
    }
    // A pixel of (x, y) as the background leaves it: no object, the background colour.
    void reset(PixelResult& px, int x, int y) const;
    // The rest of a pixel whose visible plane px.object is set (and given as `object`, so that
    // composing does not first wait to read it back from the result's cache line): its lookups
    // (`lookup(t, slot, moved)` for binding t, its SampleResult made in slot; the texture's
    // chain links first), the contour stage, the colours and goldens. rows_at(set): the pixel's
    // accumulators of row set `set`.
    template <class RowsAt, class LookupOf>
    void compose(PixelResult& px, int object, RowsAt rows_at, LookupOf lookup) const;
    // The contour stage's colour from the shape's lookup (raw unrounded T and λ) and the
    // inside and outside colours.
    Rgba8 contour_color(std::uint16_t t_unrounded, std::int32_t lambda, const Rgba8& in,
                        const Rgba8& out) const;
    BoundTexture bind(const Object& plane, const TextureBinding& b);

    Scene scene_;
    View view_;
    std::vector<MipChain> chains_;
    std::vector<TextureImage> images_; // images_[k]: chains_[k] in address.layout
    std::vector<PlaneSetup> planes_;
    std::vector<const PerspectiveSetup*> row_sets_; // every plane's and every binding's rows
    PerspectiveUnit persp_;
    LodUnit lod_;
    AddressUnit address_;
    TrilinearUnit trilinear_;
    std::optional<ContourUnit> contour_; // only when has_contour_
    bool has_contour_ = false;
    // The one plane of a scene with one (free forms aside): visible where its N_w > 0.
    static constexpr int kNoPlane = -1, kSeveralPlanes = -2;
    int only_plane_ = kNoPlane; // its index in planes_, or kNoPlane, kSeveralPlanes
    PipelineOptions options_;
    std::unique_ptr<FreeformPath> freeform_;
    Lambda footprint_levels_; // contour_input_offset(): the LOD's λ less this is the contour's
};

} // namespace texsim
