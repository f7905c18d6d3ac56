// The output rules of every command (docs/outputs.md). An output path is resolved first
// (every symlink followed, so a link is written through and kept):
//  - a new name or a regular file is written to a temporary beside the target,
//    NAME.tmp.<pid> (NAME shortened with a hash when that would exceed NAME_MAX), and renamed
//    onto the target only when every output of the run is complete, so a failure anywhere
//    leaves no output at all: each writer seals its temporary first, and only then are all of
//    them published (run_frame, the CLI);
//  - a FIFO, a character device, a socket or a process's descriptor (/dev/stdout, /dev/fd/N,
//    /proc/PID/fd/N) is written in place and never replaced: a streamed output (the trace)
//    goes straight to it, the others are copied into it from a temporary in $TMPDIR when they
//    are published.
// Every temporary is registered for interrupt_cleanup(): SIGINT, SIGTERM, SIGHUP and SIGPIPE
// remove them, then the signal takes its default action. A PendingFile also removes the
// temporaries of its target left by processes that no longer exist (after a SIGKILL).
#pragma once

#include <string>
#include <sys/types.h>
#include <utility>
#include <vector>

namespace texsim {

// Where an output's bytes go.
struct OutputPlace {
    std::string path;      // as given: what messages name
    std::string target;    // symlinks resolved: the file a temporary is renamed onto
    bool in_place = false; // a FIFO, a device, a socket or a descriptor: written, never replaced
    bool exists = false;
    dev_t dev = 0; // with `exists`: the file's identity
    ino_t ino = 0;
};

// Resolves an output path; InputError naming it when it is empty, a folder, inside a folder
// that does not exist or is not writable, or not writable itself.
OutputPlace resolve_output(const std::string& path);

// The temporary of `target` written by process `pid`: TARGET.tmp.PID beside it, the name part
// shortened (a prefix and a hash of the name) so that it fits NAME_MAX.
std::string temporary_name(const std::string& target, long pid);

// An output of a run: the option that names it and its path.
struct NamedOutput {
    std::string option, path;
};
// Checks a run's outputs before any work: each resolvable (resolve_output), none empty, no two
// the same file, none the same file as one of `inputs`. InputError naming the option and path.
void check_outputs(const std::vector<NamedOutput>& outputs,
                   const std::vector<std::string>& inputs = {});
// Whether one of `outputs` is this process's standard output (its progress and summaries then
// go to stderr).
bool writes_stdout(const std::vector<NamedOutput>& outputs);

// Installs the handlers of SIGINT, SIGTERM, SIGHUP and SIGPIPE that remove every registered
// temporary and then re-raise the signal with its default action (exit status 128 + N). The
// `texsim` process calls it once at start.
void install_interrupt_cleanup();

// How a PendingFile whose output is written in place gets its bytes.
enum class InPlace {
    copy,   // written to a temporary in $TMPDIR, copied into the output by publish()
    stream, // the writer opens the output itself (tmp() is the path, writes_in_place())
};

class PendingFile {
public:
    explicit PendingFile(std::string path, InPlace in_place = InPlace::copy);
    ~PendingFile(); // removes an unpublished temporary
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;

    const std::string& path() const { return place_.path; }
    // The file the writer opens: a temporary, or the output itself when writes_in_place().
    const std::string& tmp() const { return tmp_; }
    // The writer must open tmp() without creating or truncating it (a pipe, a device).
    bool writes_in_place() const { return place_.in_place && !temporary_; }
    // publish() copies the temporary into an in-place output (it can fail: a full device).
    bool publishes_by_copy() const { return place_.in_place && temporary_; }
    // Renames the temporary onto the target, or copies it into the in-place output; InputError
    // naming the path if that fails.
    void publish();
    bool published() const { return published_; }

private:
    OutputPlace place_;
    std::string tmp_;
    bool temporary_ = false; // tmp_ is ours: registered, removed unless published
    int slot_ = -1;          // in the interrupt registry
    bool published_ = false;
};

// Writes whole texts to their paths under these rules, together: every temporary is written
// before any is published. InputError naming the path that failed.
struct OutputText {
    std::string path, text;
};
void write_outputs(const std::vector<OutputText>& files);

} // namespace texsim
