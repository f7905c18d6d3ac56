// Image files, through OpenImageIO in a module loaded on first use (libtexsim_oiio.so).
//
// OpenImageIO links some 260 shared libraries (codecs, OpenCV, GStreamer, DICOM); a process that
// links it spends about half a second in the dynamic loader and their constructors before
// `main`. Most texsim commands read no image (procedural textures, traces, sweeps, diffs), so
// the model names no OpenImageIO type: what touches an image file goes through the table
// below, and the module that fills it is loaded only when an image is read or written.
//
// The module is $TEXSIM_IMAGE_IO (a path) if that is set; else the first found of
// ../lib/texsim/libtexsim_oiio.so beside the running executable (the build tree's and an
// installed tree's layout), the install prefix's as configured, the build tree's. The module and
// its users come from one build (kAbi is checked). Functions return false (or null) with
// OpenImageIO's message in `error`; they never throw.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace texsim::image_io {

// Bumped whenever anything below changes.
inline constexpr int kAbi = 2;

// An image file's header as OpenImageIO reports it (subimage 0, MIP level 0). The data window
// (what read_* returns) starts at (x, y, z); the full window is the image's own extent, which
// for an OpenVDB grid is the active voxels' bounding box inside a tile-aligned data window.
struct ImageHeader {
    int width = 0, height = 0, depth = 0; // the data window, texels
    int x = 0, y = 0, z = 0;              // its origin
    std::array<int, 3> full_origin{}, full_size{};
    int channels = 0;
    int alpha_channel = -1;        // -1: none named
    bool deep = false;             // several samples per texel
    std::uint64_t pixel_bytes = 0; // bytes of one texel in the file's own formats
};

class ImageReader {
public:
    virtual ~ImageReader() = default;
    virtual const ImageHeader& header() const = 0;
    // Channels [0, channels) of every texel of the data window, row-major from the top row
    // (and slice by slice for a volume), converted by
    // OpenImageIO to 8-bit unsigned (0 … 255) or float (0 … 1 for integer formats). A read
    // that reports success but recorded an error (a truncated file) fails.
    virtual bool read_uint8(int channels, std::uint8_t* dst, std::string& error) = 0;
    virtual bool read_float(int channels, float* dst, std::string& error) = 0;
};

// An OpenEXR file written scanline by scanline.
struct ExrChannel {
    std::string name;
    bool half = false; // 16-bit float, else 32-bit
};
struct ExrSpec {
    int width = 0, height = 0;
    std::vector<ExrChannel> channels;
    int alpha_channel = -1;
    std::string compression;                                     // OpenImageIO's name ("zip")
    std::vector<std::pair<std::string, std::string>> attributes; // string metadata
};
class ExrWriter {
public:
    virtual ~ExrWriter() = default;
    // One row of width × channels floats.
    virtual bool write_scanline(int y, const float* row, std::string& error) = 0;
    // Finishes the file; the destructor closes an unfinished one without reporting.
    virtual bool close(std::string& error) = 0;
};

// One level of a texture, 8-bit RGBA texels row-major.
struct Rgba8Level {
    int width = 0, height = 0;
    const std::uint8_t* texels = nullptr; // width × height × 4 bytes
};

// OpenImageIO's TextureSystem on a list of lookups (texsim bench's reference row).
enum class TextureWrap { Periodic, Mirror, Clamp, Black };
enum class TextureInterp { Closest, Bilinear };
enum class TextureMip { None, OneLevel, Trilinear };
struct TextureOptions {
    TextureWrap wrap_s = TextureWrap::Periodic, wrap_t = TextureWrap::Periodic;
    TextureInterp interp = TextureInterp::Bilinear;
    TextureMip mip = TextureMip::Trilinear;
};
struct TextureLookup {
    std::uint32_t texture = 0; // index into the files given to TextureLookups
    std::uint32_t options = 0; // index into the options given
    float s = 0, t = 0, dsdx = 0, dtdx = 0, dsdy = 0, dtdy = 0;
};
class TextureLookups {
public:
    virtual ~TextureLookups() = default;
    // Every lookup once on the calling thread; the sum of the red results (so that none is
    // optimised away), or false with the message.
    virtual bool run(const std::vector<TextureLookup>& lookups, double& sum,
                     std::string& error) = 0;
};

// What the module provides.
struct Module {
    int abi = 0;
    const char* library_version = ""; // OpenImageIO's version string
    // Straight (unassociated) alpha if `unassociated_alpha`: the file's values as stored.
    std::unique_ptr<ImageReader> (*open)(const std::string& path, bool unassociated_alpha,
                                         std::string& error) = nullptr;
    std::unique_ptr<ExrWriter> (*create_exr)(const std::string& path, const ExrSpec& spec,
                                             std::string& error) = nullptr;
    // Every level into one tiled (16 × 16) UINT8 TIFF, "Plain Texture", each level appended as
    // a MIP level (or a subimage, which the TIFF reader presents as MIP levels).
    bool (*write_mip_tiff)(const std::string& path, const std::vector<Rgba8Level>& levels,
                           std::string& error) = nullptr;
    // OpenImageIO's shared TextureSystem over `files` (no automip, no autotile); the files
    // are dropped from its cache when the TextureLookups is destroyed.
    std::unique_ptr<TextureLookups> (*texture_lookups)(const std::vector<std::string>& files,
                                                       const std::vector<TextureOptions>& options,
                                                       std::string& error) = nullptr;
};

// Why `path` is not handed to OpenImageIO, or "" if it may be: OpenImageIO tries every format
// plugin on a file it cannot identify, and on a folder some of them (libheif) loop allocating,
// on a pipe or a device they block; so only a regular file is opened.
std::string not_a_regular_file(const std::string& path);

// The module, loaded on the first call (thread-safe). InputError naming every place looked in
// if it cannot be loaded, or if it is from another build.
const Module& module();

} // namespace texsim::image_io

// The module's one entry point.
extern "C" const texsim::image_io::Module* texsim_image_io_module();
