// Writes the DDS test pattern (tests/dds_writer.hpp): make_dds bc1|bc3 WIDTH HEIGHT OUT.dds.
// scenes/plane_bc1.dds is `make_dds bc1 64 64 scenes/plane_bc1.dds` (docs/scenes.md); the test
// make_dds.scene_texture checks that it still is.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dds_writer.hpp"

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: make_dds bc1|bc3 WIDTH HEIGHT OUT.dds\n");
        return 2;
    }
    const std::string fmt = argv[1];
    const int w = std::atoi(argv[2]), h = std::atoi(argv[3]);
    if ((fmt != "bc1" && fmt != "bc3") || w < 1 || h < 1 || w > 4096 || h > 4096) {
        std::fprintf(stderr, "make_dds: expected bc1 or bc3 and sizes 1 … 4096\n");
        return 2;
    }
    const auto f = fmt == "bc1" ? texsim::BlockFormat::Bc1 : texsim::BlockFormat::Bc3;
    texsim::testing::write_file(argv[4], texsim::testing::dds_test_file(f, w, h));
    return 0;
}
