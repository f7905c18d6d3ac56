// The `texsim` command line (SPEC §6). run() is main() without the process: tests call it
// in-process with their own streams.
#pragma once

#include <iosfwd>

namespace texsim::cli {

// Exit status: 0 success, 1 a difference found (diff) or a failed accuracy check, 2 an error
// in the input or the command line.
int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

} // namespace texsim::cli
