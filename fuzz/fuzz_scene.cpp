// libFuzzer target: the scene and hardware-configuration loader on arbitrary bytes.
//
// Each input is written to a scene file in a private temporary folder and loaded with
// texsim::load_scene. An InputError is the loader's documented answer to bad input; any other
// exception escaping, a crash, a hang or a sanitizer report is a finding. A scene that loads is
// also taken through the per-plane setup (view, perspective and LOD setup: cheap, no textures
// are built), which must accept whatever the loader accepted.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

#include "texsim/error.hpp"
#include "texsim/lod.hpp"
#include "texsim/perspective.hpp"
#include "texsim/scene.hpp"
#include "texsim/view.hpp"

namespace {

const std::string& scene_path() {
    static const std::string path = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string dir = std::string(tmp && *tmp ? tmp : "/tmp") + "/texsim-fuzz-XXXXXX";
        if (!::mkdtemp(dir.data())) std::abort();
        return dir + "/scene.json";
    }();
    return path;
}

void setup(const texsim::Scene& s) {
    const texsim::View view = texsim::make_view(s.camera);
    for (const texsim::Object& o : s.objects) {
        int w = 1, h = 1;
        if (o.texture) {
            const texsim::TextureDesc& t = s.textures.at(o.texture->texture);
            if (t.kind != texsim::TextureKind::Image) w = t.width, h = t.height;
        }
        (void)texsim::make_perspective_setup(view, o, w, h, s.hardware);
        (void)texsim::make_perspective_setup(view, o, 1, 1, s.hardware);
        if (o.texture) (void)texsim::make_lod_setup(view, o, w, h, 15, *o.texture, s.hardware);
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = scene_path();
    {
        std::ofstream f(path, std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
        if (!f) std::abort();
    }
    try {
        setup(texsim::load_scene(path));
    } catch (const texsim::InputError&) {
        // The documented answer to bad input.
    }
    return 0;
}
