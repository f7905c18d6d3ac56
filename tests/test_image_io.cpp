// The image I/O module (src/image_io/image_io.hpp): texsim does not link OpenImageIO, a run that
// reads and writes no image never loads it, and a module that cannot be loaded is a plain
// error (exit 2, no output) naming where it was looked for.
#include <cstdio>
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "image_io/image_io.hpp"
#include "process_util.hpp"
#include "test_util.hpp"

namespace texsim::testing {
namespace {

const std::string kScene = std::string(TEXSIM_SOURCE_DIR) + "/scenes/regress/plane_checker.json";

std::string shell_output(const std::string& command) {
    std::string out;
    FILE* p = ::popen(command.c_str(), "r");
    REQUIRE(p);
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    REQUIRE(::pclose(p) == 0);
    return out;
}

} // namespace

TEST_CASE("image_io: the texsim binary does not link OpenImageIO (the sanitizer build does)") {
    const std::string needed = shell_output("ldd '" + std::string(TEXSIM_BINARY) + "'");
    CHECK(needed.find("libhwy") != std::string::npos); // ldd listed the libraries at all
#ifdef TEXSIM_IMAGE_IO_PRELINKED
    // src/CMakeLists.txt: the module is linked at start, for LeakSanitizer.
    CHECK(needed.find("libtexsim_oiio.so") != std::string::npos);
#else
    CHECK(needed.find("libOpenImageIO") == std::string::npos);
#endif
}

TEST_CASE("image_io: a run that touches no image needs no module, and gives the same trace") {
    TempDir dir;
    const ProcessResult with =
        run_texsim({"trace", kScene, "-o", dir.file("with.trace"), "--quiet"});
    REQUIRE(with.status == 0);
    const ProcessResult without =
        run_texsim({"trace", kScene, "-o", dir.file("without.trace"), "--quiet"}, "",
                   {{"TEXSIM_IMAGE_IO", dir.file("no-such-module.so")}});
    REQUIRE(without.status == 0);
    CHECK(read_all(dir.file("with.trace")) == read_all(dir.file("without.trace")));
}

TEST_CASE("image_io: a module that is missing or not a library is exit 2, named, no output") {
    TempDir dir;
    const std::string not_a_library = dir.write("not-a-library.so", "texsim\n");
    for (const std::string& module : {dir.file("no-such-module.so"), not_a_library}) {
        CAPTURE(module);
        const ProcessResult r = run_texsim({"render", kScene, "-o", dir.file("out.exr")}, "",
                                           {{"TEXSIM_IMAGE_IO", module}});
        CHECK(r.status == 2);
        CHECK(r.err.find("libtexsim_oiio.so: cannot load the image I/O module") !=
              std::string::npos);
        CHECK(r.err.find(module) != std::string::npos);
        CHECK(r.err.find("TEXSIM_IMAGE_IO") != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(dir.file("out.exr")));
    }
}

TEST_CASE("image_io: the module named by TEXSIM_IMAGE_IO writes the same EXR as the one found") {
    TempDir dir;
    const std::vector<std::pair<std::string, std::string>> epoch{
        {"SOURCE_DATE_EPOCH", "1700000000"}};
    REQUIRE(
        run_texsim({"render", kScene, "-o", dir.file("found.exr"), "--quiet"}, "", epoch).status ==
        0);
    auto named = epoch;
    named.emplace_back("TEXSIM_IMAGE_IO", TEXSIM_IMAGE_IO_MODULE);
    REQUIRE(
        run_texsim({"render", kScene, "-o", dir.file("named.exr"), "--quiet"}, "", named).status ==
        0);
    const std::string found = read_all(dir.file("found.exr"));
    CHECK(found.size() > 1000);
    CHECK(found == read_all(dir.file("named.exr")));
}

TEST_CASE("image_io: the module loads in-process and reports OpenImageIO's version") {
    const image_io::Module& m = image_io::module();
    CHECK(m.abi == image_io::kAbi);
    CHECK(std::string(m.library_version).find('.') != std::string::npos);
    CHECK(&image_io::module() == &m); // loaded once
}

} // namespace texsim::testing
