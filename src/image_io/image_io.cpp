// Loads the image I/O module on first use (image_io.hpp says where it is looked for).
#include "image_io/image_io.hpp"

#include "texsim/error.hpp"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <system_error>

namespace texsim::image_io {
namespace {

constexpr const char* kModuleFile = "libtexsim_oiio.so";

std::vector<std::string> candidates() {
    // Named by the user: that one only.
    if (const char* env = std::getenv("TEXSIM_IMAGE_IO"); env && *env) return {env};
    std::vector<std::string> c;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec)
        c.push_back((exe.parent_path() / ".." / "lib" / "texsim" / kModuleFile)
                        .lexically_normal()
                        .string());
#ifdef TEXSIM_IMAGE_IO_INSTALLED
    c.push_back(TEXSIM_IMAGE_IO_INSTALLED);
#endif
#ifdef TEXSIM_IMAGE_IO_BUILT
    c.push_back(TEXSIM_IMAGE_IO_BUILT);
#endif
    return c;
}

const Module* load() {
    std::string tried;
    for (const std::string& path : candidates()) {
        if (::access(path.c_str(), F_OK) != 0) {
            tried += "\n  " + path + ": no such file";
            continue;
        }
        // Never unloaded: OpenImageIO's static state outlives any caller.
        void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* e = ::dlerror();
            tried += "\n  " + path + ": " + (e ? e : "cannot load");
            continue;
        }
        using Entry = const Module* (*)();
        const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "texsim_image_io_module"));
        const Module* m = entry ? entry() : nullptr;
        if (!m || m->abi != kAbi) {
            tried += "\n  " + path + ": from another build of texsim (interface " +
                     std::to_string(m ? m->abi : 0) + ", expected " + std::to_string(kAbi) + ")";
            continue;
        }
        return m;
    }
    throw InputError(kModuleFile, "cannot load the image I/O module (OpenImageIO), needed to "
                                  "read or write an image; looked in:" +
                                      tried + "\nset TEXSIM_IMAGE_IO to its path");
}

} // namespace

std::string not_a_regular_file(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return errno == ENOENT ? "no such file" : std::strerror(errno);
    if (S_ISDIR(st.st_mode)) return "it is a folder, not a file";
    if (!S_ISREG(st.st_mode)) return "not a regular file";
    return "";
}

const Module& module() {
    static std::once_flag once;
    static const Module* m = nullptr;
    std::call_once(once, [] { m = load(); });
    return *m;
}

} // namespace texsim::image_io
