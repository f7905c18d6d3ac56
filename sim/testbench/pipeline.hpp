// The functional model of the texture unit for a scene, composed once from what the scene uses,
// and the per-pixel evaluation of the bit-exact stages beside their golden models.
//
// A pixel runs: perspective → (for each texture the visible object samples) LOD → address →
// texel fetch → trilinear → (contour objects) contour and the two-layer blend. Every stage's
// outputs, the stage-local golden (the same inputs in double) and the end-to-end golden (the
// golden chain from the exact plane) are kept in a PixelResult for the testbench's sinks:
// statistics, EXR channels, traces.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "testbench/freeform_result.hpp"
#include "testbench/volume_path.hpp"
#include "texsim/address.hpp"
#include "texsim/config.hpp"
#include "texsim/contour.hpp"
#include "texsim/lod.hpp"
#include "texsim/perspective.hpp"
#include "texsim/scene.hpp"
#include "texsim/texture.hpp"
#include "texsim/trilinear.hpp"
#include "texsim/view.hpp"

namespace texsim {

// One texture lookup of a pixel: the bit-exact stages and both goldens.
struct SampleResult {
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

struct PixelResult {
    int x = 0, y = 0;
    int object = -1; // visible object, −1 = background
    PerspectiveOut persp;
    PerspectiveGolden persp_local, persp_e2e;
    std::optional<SampleResult> texture;
    std::optional<ContourResult> contour;
    std::optional<FreeformResult> freeform; // a free form is visible (persp is then unused)
    std::optional<VolumePixel> volume;      // its volume features (volume_path.hpp), if it has any
    Rgba8 color{};
    std::array<double, 4> color_e2e{}; // end-to-end golden final colour, 0 … 255
};

// A texture binding resolved when the pipeline is built. Each has its own perspective rows:
// u, v are in level-0 texels of this texture.
struct BoundTexture {
    const Object* plane = nullptr;
    const MipChain* chain = nullptr;
    TextureBinding binding;
    PerspectiveSetup persp;
    AddressSetup address;
    LodSetup lod;
    std::size_t rows = 0; // index of its accumulators in the pipeline's row set
};

struct PlaneSetup {
    bool free_form = false; // a free form's slot (freeform.hpp traces it): no plane rows
    PerspectiveSetup persp; // in units of the plane's (s, t): decides visibility
    std::size_t rows = 0;
    std::optional<BoundTexture> texture;
    std::optional<BoundTexture> shape, inside, outside; // contour
    Rgba8 color{};
};

class FreeformPath;

class Pipeline {
public:
    explicit Pipeline(const Scene& scene);
    ~Pipeline();
    Pipeline(const Pipeline&) = delete; // holds pointers into itself
    Pipeline& operator=(const Pipeline&) = delete;

    const Scene& scene() const { return scene_; }
    const View& view() const { return view_; }
    const std::vector<PlaneSetup>& planes() const { return planes_; }
    const std::vector<MipChain>& textures() const { return chains_; }
    bool has_contour() const { return has_contour_; }
    // The free-form path, composed when the scene has free forms (else null).
    const FreeformPath* freeform() const { return freeform_.get(); }

    // Evaluates pixel (x, y); `rows` are the accumulators of every perspective row set at
    // this pixel, advanced by the caller with forward differences along the scanline.
    PixelResult evaluate(int x, int y, const std::vector<PerspectiveNumerators>& rows) const;
    // Starts a scanline: the accumulators at (x0, y).
    std::vector<PerspectiveNumerators> start_row(int x0, int y) const;
    void step_row(std::vector<PerspectiveNumerators>& rows) const;

private:
    BoundTexture bind(const Object& plane, const TextureBinding& b);
    SampleResult sample(const BoundTexture& t, const std::vector<PerspectiveNumerators>& rows,
                        int x, int y, PerspectiveOut* persp_out = nullptr,
                        PerspectiveGolden* local = nullptr, PerspectiveGolden* e2e = nullptr) const;

    Scene scene_;
    View view_;
    std::vector<MipChain> chains_;
    std::vector<PlaneSetup> planes_;
    std::vector<const PerspectiveSetup*> row_sets_; // every plane's and every binding's rows
    PerspectiveUnit persp_;
    LodUnit lod_;
    AddressUnit address_;
    TrilinearUnit trilinear_;
    ContourUnit contour_;
    bool has_contour_ = false;
    std::unique_ptr<FreeformPath> freeform_;
    Lambda footprint_levels_; // log2 of lod.footprint's factor: 1 for paper, 0 for vulkan
};

// Texels of one level's footprint, border colour where the address says so.
Quad fetch_quad(const MipChain& chain, const LevelAddress& a, const Rgba8& border);

} // namespace texsim
