// Measured object-arrays from files (volume_texture.hpp, docs/scenes.md "volume_file"): an
// OpenVDB grid written by OpenVDB's own Python module and a DICOM series written by DCMTK's
// img2dcm, made here at test time, load voxel for voxel; the phantom written to either renders
// exactly as the procedural phantom; bad files are errors naming the file.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "test_util.hpp"
#include "testbench/testbench.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"
#include "texsim/volume_texture.hpp"
#include "unit/pipeline.hpp"

using namespace texsim;
using texsim::testing::TempDir;

namespace {

// A scalar volume of 8-bit values, x fastest.
struct Voxels {
    int nx = 0, ny = 0, nz = 0;
    std::vector<std::uint8_t> v;
    std::uint8_t at(int x, int y, int z) const {
        return v[(std::size_t(z) * std::size_t(ny) + std::size_t(y)) * std::size_t(nx) +
                 std::size_t(x)];
    }
};

Voxels pattern(int nx, int ny, int nz) {
    Voxels p{nx, ny, nz, {}};
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x)
                p.v.push_back(std::uint8_t((7 * x + 11 * y + 13 * z + 3) % 256));
    return p;
}

void run(const std::string& command) {
    INFO(command);
    REQUIRE(std::system(command.c_str()) == 0);
}

// An OpenVDB FloatGrid with every voxel of the box active, value/255 (which OpenImageIO's
// conversion to 8 bits gives back exactly), written by OpenVDB's Python module.
std::string write_vdb(const TempDir& dir, const Voxels& p) {
    const std::string raw = dir.file("voxels.raw"), out = dir.file("volume.vdb");
    std::ofstream(raw, std::ios::binary)
        .write(reinterpret_cast<const char*>(p.v.data()), std::streamsize(p.v.size()));
    const std::string script = dir.write("write_vdb.py", R"(import sys
import pyopenvdb as vdb
raw, out, nx, ny, nz = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
data = open(raw, "rb").read()
grid = vdb.FloatGrid()
grid.name = "density"
acc = grid.getAccessor()
for z in range(nz):
    for y in range(ny):
        for x in range(nx):
            acc.setValueOn((x, y, z), data[(z * ny + y) * nx + x] / 255.0)
vdb.write(out, grids=[grid])
)");
    run("/usr/bin/python3 '" + script + "' '" + raw + "' '" + out + "' " + std::to_string(p.nx) +
        " " + std::to_string(p.ny) + " " + std::to_string(p.nz));
    return out;
}

// One DICOM file per slice (MONOCHROME2, 8 bits) by DCMTK's img2dcm from an 8-bit grey BMP.
std::vector<std::string> write_dicom_series(const TempDir& dir, const Voxels& p) {
    std::vector<std::string> files;
    for (int z = 0; z < p.nz; ++z) {
        const std::string bmp = dir.file("slice" + std::to_string(z) + ".bmp");
        const std::string dcm = dir.file("slice" + std::to_string(z) + ".dcm");
        auto out = OIIO::ImageOutput::create(bmp);
        REQUIRE(out);
        REQUIRE(out->open(bmp, OIIO::ImageSpec(p.nx, p.ny, 1, OIIO::TypeDesc::UINT8)));
        REQUIRE(out->write_image(OIIO::TypeDesc::UINT8,
                                 &p.v[std::size_t(z) * std::size_t(p.nx) * std::size_t(p.ny)]));
        REQUIRE(out->close());
        run("img2dcm -q -i BMP '" + bmp + "' '" + dcm + "'");
        files.push_back(dcm);
    }
    return files;
}

void check_voxels(const Volume& v, const Voxels& p) {
    REQUIRE(v.size(0) == p.nx);
    REQUIRE(v.size(1) == p.ny);
    REQUIRE(v.size(2) == p.nz);
    int wrong = 0;
    for (int z = 0; z < p.nz; ++z)
        for (int y = 0; y < p.ny; ++y)
            for (int x = 0; x < p.nx; ++x) {
                const std::uint8_t g = p.at(x, y, z);
                if (v.at(x, y, z) != Rgba8{g, g, g, g}) ++wrong;
            }
    CHECK(wrong == 0);
}

Voxels phantom_voxels(int n) {
    const Volume ph = make_shepp_logan_3d(n, n, n);
    Voxels p{n, n, n, {}};
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) p.v.push_back(ph.at(x, y, z)[0]);
    return p;
}

// scenes/regress/tomography.json with its phantom (of n³ voxels) replaced by `texture`.
std::string tomography_with(const TempDir& dir, const std::string& name, int n,
                            const std::string& texture) {
    std::string s =
        texsim::testing::read_all(texsim::testing::source_path("scenes/regress/tomography.json"));
    const std::string head = R"("head": {)";
    const auto a = s.find(head);
    REQUIRE(a != std::string::npos);
    const auto b = s.find('}', a);
    std::string t = texture;
    if (t.empty())
        t = R"("head": {"type": "phantom", "size": [)" + std::to_string(n) + ", " +
            std::to_string(n) + ", " + std::to_string(n) + R"(], "densities": "yu_ye_wang"})";
    s.replace(a, b + 1 - a, t);
    return dir.write(name, s);
}

std::vector<Rgba8> colours(const Scene& s) {
    struct Collect final : FrameSink {
        std::vector<Rgba8> c;
        void pixel(const PixelResult& px) override { c.push_back(px.color); }
    } c;
    const Pipeline p(s);
    run_frame(p, {&c}, nullptr);
    return c.c;
}

std::string load_error(const std::string& scene) {
    try {
        load_scene(scene);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("volume_file: an OpenVDB grid loads voxel for voxel (its active bounding box)") {
    TempDir dir;
    const Voxels p = pattern(5, 4, 3);
    const std::string vdb = write_vdb(dir, p);
    CHECK(volume_file_size({vdb}, false, "where") == std::array<int, 3>{5, 4, 3});
    check_voxels(load_volume_file({vdb}, false, "where"), p);
}

TEST_CASE("volume_file: a DICOM series loads slice by slice") {
    TempDir dir;
    const Voxels p = pattern(5, 4, 3);
    const std::vector<std::string> series = write_dicom_series(dir, p);
    CHECK(volume_file_size(series, true, "where") == std::array<int, 3>{5, 4, 3});
    check_voxels(load_volume_file(series, true, "where"), p);
}

TEST_CASE("volume_file: the phantom from a .vdb or a DICOM series renders as the procedural one") {
    TempDir dir;
    constexpr int n = 32;
    const Voxels p = phantom_voxels(n);
    const std::string vdb = write_vdb(dir, p);
    const std::vector<std::string> series = write_dicom_series(dir, p);
    std::string slices;
    for (const std::string& f : series) slices += (slices.empty() ? "\"" : ", \"") + f + "\"";

    const Scene procedural = load_scene(tomography_with(dir, "procedural.json", n, ""));
    const Scene from_vdb = load_scene(tomography_with(
        dir, "vdb.json", n, R"("head": {"type": "volume_file", "file": "volume.vdb"})"));
    const Scene from_dicom = load_scene(tomography_with(
        dir, "dicom.json", n, R"("head": {"type": "volume_file", "slices": [)" + slices + "]}"));
    REQUIRE(from_vdb.volume.textures.at(0).size == std::array<int, 3>{n, n, n});
    const std::vector<Rgba8> expected = colours(procedural);
    // The phantom is not empty in this view: some pixels differ from the background.
    int lit = 0;
    for (const Rgba8& c : expected) lit += c != procedural.background;
    CHECK(lit > 100);
    CHECK(colours(from_vdb) == expected);
    CHECK(colours(from_dicom) == expected);
}

TEST_CASE("volume_file: bad files and keys are errors naming the file and the key") {
    TempDir dir;
    const Voxels p = pattern(5, 4, 3);
    const std::string vdb = write_vdb(dir, p);
    const std::vector<std::string> series = write_dicom_series(dir, p);
    const Voxels other = pattern(6, 4, 1);
    TempDir dir2;
    const std::string odd_slice = write_dicom_series(dir2, other).at(0);
    const auto scene_with = [&](const std::string& texture) {
        return tomography_with(dir, "bad.json", 0, R"("head": )" + texture);
    };
    struct Case {
        std::string texture;
        std::vector<std::string> needles;
    };
    const std::vector<Case> cases = {
        {R"({"type": "volume_file", "file": "missing.vdb"})",
         {"textures.head.file", "missing.vdb", "no such file"}},
        {R"({"type": "volume_file", "file": ")" + series[0] + "\"}",
         {"textures.head.file", "slice0.dcm", "a 2D image", "'slices'"}},
        {R"({"type": "volume_file", "slices": ["volume.vdb"]})",
         {"textures.head.slices", "volume.vdb", "a slice must be a 2D image", "5x4x3"}},
        {R"({"type": "volume_file", "slices": [")" + series[0] + R"(", ")" + odd_slice + "\"]}",
         {"textures.head.slices", "6x4", "all slices must be of one size"}},
        {R"({"type": "volume_file", "file": "volume.vdb", "size": [5, 4, 3]})",
         {"textures.head.size", "the file's own"}},
        {R"({"type": "volume_file", "file": "volume.vdb", "slices": ["volume.vdb"]})",
         {"textures.head", "either 'file' or 'slices'"}},
        {R"({"type": "volume_file"})", {"textures.head", "either 'file' or 'slices'"}},
        {R"({"type": "phantom", "size": [8, 8, 8], "file": "volume.vdb"})",
         {"textures.head.file", "applies to volume_file only"}},
        {R"({"type": "volume_file", "file": ")" + dir.path().string() + "\"}",
         {"textures.head.file", "it is a folder"}},
    };
    for (const Case& c : cases) {
        CAPTURE(c.texture);
        const std::string scene = scene_with(c.texture);
        const std::string what = load_error(scene);
        INFO("error: " << what);
        REQUIRE(!what.empty());
        CHECK(what.find(scene) != std::string::npos);
        for (const std::string& needle : c.needles) CHECK(what.find(needle) != std::string::npos);
    }
    // The command line: exit 2 and no output.
    const auto r = texsim::testing::run_cli(
        {"render", scene_with(cases[0].texture), "-o", dir.file("out.exr")});
    CHECK(r.code == 2);
    CHECK(r.err.find("missing.vdb") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir.file("out.exr")));
}
