#include "testbench/pending_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <unistd.h>

#include "texsim/error.hpp"

namespace texsim {

PendingFile::PendingFile(std::string path)
    : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {}

PendingFile::~PendingFile() {
    if (!published_) std::remove(tmp_.c_str());
}

void PendingFile::publish() {
    if (published_) return;
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
        const int err = errno;
        throw InputError(path_, std::string("cannot move the finished file into place: ") +
                                    std::strerror(err));
    }
    published_ = true;
}

} // namespace texsim
