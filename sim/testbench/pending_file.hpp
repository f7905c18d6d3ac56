// An output file written beside its destination (PATH.tmp.<pid>) and renamed onto it only when
// every output of the run is complete, so a failure anywhere leaves no output at all: each
// writer seals its temporary first, and only then are all of them published (run_frame, the
// CLI). A PendingFile that is destroyed unpublished removes its temporary.
#pragma once

#include <string>

namespace texsim {

class PendingFile {
public:
    explicit PendingFile(std::string path);
    ~PendingFile();
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;

    const std::string& path() const { return path_; }
    const std::string& tmp() const { return tmp_; }
    // Renames the temporary onto the path; InputError naming the path if that fails.
    void publish();
    bool published() const { return published_; }

private:
    std::string path_, tmp_;
    bool published_ = false;
};

} // namespace texsim
