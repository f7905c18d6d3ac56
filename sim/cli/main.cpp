#include <iostream>

#include "cli/cli.hpp"
#include "testbench/pending_file.hpp"

int main(int argc, char** argv) {
    // An interrupted run removes its temporaries (docs/outputs.md); tests call cli::run
    // in-process without it.
    texsim::install_interrupt_cleanup();
    return texsim::cli::run(argc, argv, std::cout, std::cerr);
}
