// libFuzzer target: the stage-trace reader (texsim::trace::validate) on arbitrary bytes.
// An InputError is the reader's documented answer to a malformed trace; any other exception
// escaping, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "texsim/error.hpp"
#include "texsim/trace.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    try {
        (void)texsim::trace::validate(in, "fuzz.trace");
    } catch (const texsim::InputError&) {
        // The documented answer to a malformed trace.
    }
    return 0;
}
