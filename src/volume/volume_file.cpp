// Measured object-arrays from files (volume_texture.hpp): an OpenVDB grid or a stack of 2D
// slices (a DICOM series), through the image I/O module.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/strict_json.hpp"
#include "image_io/image_io.hpp"
#include "texsim/error.hpp"
#include "texsim/volume_texture.hpp"

namespace texsim {
namespace {

// 8-bit channels of one file's data window, read at once (a 512³ volume of 1 channel is 2^27).
constexpr std::uint64_t kMaxDataBytes = std::uint64_t(1) << 28;

[[noreturn]] void fail_volume(const std::string& where, const std::string& file,
                              const std::string& what) {
    throw InputError(where, "cannot read volume file '" + printable_path(file) + "': " + what);
}

std::string first_line(std::string msg) {
    if (const auto nl = msg.find('\n'); nl != std::string::npos) msg.resize(nl);
    return msg.empty() ? "not an image OpenImageIO reads" : printable(msg, 200);
}

// The file opened, with its extent (the full window) checked: a volume for `slice` false, a 2D
// image for true.
std::unique_ptr<image_io::ImageReader> open_volume_part(const std::string& file, bool slice,
                                                        const std::string& where) {
    if (const std::string why = image_io::not_a_regular_file(file); !why.empty())
        fail_volume(where, file, why);
    std::string error;
    auto in = image_io::module().open(file, /*unassociated_alpha=*/false, error);
    if (!in) fail_volume(where, file, first_line(error));
    const image_io::ImageHeader& h = in->header();
    const auto& n = h.full_size;
    if (h.deep) fail_volume(where, file, "a deep image (several samples per voxel)");
    if (h.channels < 1) fail_volume(where, file, "no channels");
    const std::string extent =
        std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" + std::to_string(n[2]);
    if (slice && n[2] != 1)
        fail_volume(where, file, "a slice must be a 2D image; this one is " + extent);
    if (!slice && n[2] < 2)
        fail_volume(where, file,
                    "a 2D image (" + extent + "); a stack of 2D images is given as 'slices'");
    for (int k = 0; k < 3; ++k)
        if (n[std::size_t(k)] < 1 || n[std::size_t(k)] > kMaxVolumeFileAxis)
            fail_volume(where, file,
                        "extent " + extent + "; 1 to " + std::to_string(kMaxVolumeFileAxis) +
                            " voxels an axis are supported");
    // The full window inside the data window (what a read returns).
    const std::array<int, 3> data_origin{h.x, h.y, h.z}, data_size{h.width, h.height, h.depth};
    for (int k = 0; k < 3; ++k) {
        const std::size_t a = std::size_t(k);
        if (h.full_origin[a] < data_origin[a] ||
            h.full_origin[a] + n[a] > data_origin[a] + data_size[a])
            fail_volume(where, file, "its extent lies outside its data window");
    }
    // OpenVDB's data window is tile-aligned around the extent; bounded before any allocation.
    const std::uint64_t bytes = std::uint64_t(h.width) * std::uint64_t(h.height) *
                                std::uint64_t(h.depth) * std::uint64_t(h.channels);
    if (bytes > kMaxDataBytes)
        fail_volume(where, file,
                    "its data window " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                        "x" + std::to_string(h.depth) + " of " + std::to_string(h.channels) +
                        " channels is more than " + std::to_string(kMaxDataBytes) + " bytes");
    return in;
}

// Slice `file`'s extent against the first slice's (w, h); the slice count against the limit.
void check_slice(const std::array<int, 3>& n, int w, int h, const std::string& file,
                 const std::string& where) {
    if (n[0] != w || n[1] != h)
        fail_volume(where, file,
                    std::to_string(n[0]) + "x" + std::to_string(n[1]) + ", the first slice " +
                        std::to_string(w) + "x" + std::to_string(h) +
                        "; all slices must be of one size");
}
void check_slice_count(std::size_t count, const std::string& where) {
    if (count > std::size_t(kMaxVolumeFileAxis))
        throw InputError(where, std::to_string(count) + " slices; at most " +
                                    std::to_string(kMaxVolumeFileAxis) + " are supported");
}

// The first channel of `in`'s full window into slices z0 … of v.
void read_into(image_io::ImageReader& in, const std::string& file, const std::string& where,
               Volume& v, int z0) {
    const image_io::ImageHeader& h = in.header();
    std::vector<std::uint8_t> data(std::size_t(h.width) * std::size_t(h.height) *
                                   std::size_t(h.depth) * std::size_t(h.channels));
    std::string error;
    if (!in.read_uint8(h.channels, data.data(), error))
        fail_volume(where, file, "cannot decode: " + first_line(error));
    const auto& o = h.full_origin;
    const auto& n = h.full_size;
    for (int z = 0; z < n[2]; ++z)
        for (int y = 0; y < n[1]; ++y)
            for (int x = 0; x < n[0]; ++x) {
                const std::size_t i = ((std::size_t(o[2] - h.z + z) * std::size_t(h.height) +
                                        std::size_t(o[1] - h.y + y)) *
                                           std::size_t(h.width) +
                                       std::size_t(o[0] - h.x + x)) *
                                      std::size_t(h.channels);
                const std::uint8_t g = data[i];
                v.at(x, y, z0 + z) = {g, g, g, g};
            }
}

} // namespace

std::array<int, 3> volume_file_size(const std::vector<std::string>& files, bool slices,
                                    const std::string& where) {
    if (!slices) return open_volume_part(files.at(0), false, where)->header().full_size;
    check_slice_count(files.size(), where);
    const std::array<int, 3> first = open_volume_part(files.at(0), true, where)->header().full_size;
    for (std::size_t k = 1; k < files.size(); ++k)
        check_slice(open_volume_part(files[k], true, where)->header().full_size, first[0], first[1],
                    files[k], where);
    return {first[0], first[1], int(files.size())};
}

Volume load_volume_file(const std::vector<std::string>& files, bool slices,
                        const std::string& where) {
    // Each file opened once: its header checked, then its voxels read.
    if (slices) check_slice_count(files.size(), where);
    std::optional<Volume> v;
    for (std::size_t k = 0; k < (slices ? files.size() : 1); ++k) {
        const auto in = open_volume_part(files.at(k), slices, where);
        const auto& n = in->header().full_size;
        if (!v)
            v.emplace(n[0], n[1], slices ? int(files.size()) : n[2]);
        else
            check_slice(n, v->size(0), v->size(1), files[k], where);
        read_into(*in, files[k], where, *v, int(k));
    }
    return std::move(*v);
}

} // namespace texsim
