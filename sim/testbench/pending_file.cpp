#include "testbench/pending_file.hpp"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sys/stat.h>
#include <unistd.h>

#include "texsim/error.hpp"

namespace texsim {

namespace {

constexpr int kMaxSymlinks = 40;           // as the kernel's ELOOP limit
constexpr std::size_t kNameMax = NAME_MAX; // 255 bytes on Linux
constexpr std::size_t kPidDigits = 10;     // the widest decimal PID

bool starts_with(const std::string& s, const char* prefix) {
    return s.rfind(prefix, 0) == 0;
}

std::string fnv1a_hex(const std::string& s) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

// ---------------------------------------------------------------------------------------
// The interrupt registry: fixed storage the signal handler reads without allocating.

constexpr int kMaxTemporaries = 512; // temporaries alive at once
constexpr std::size_t kMaxTempPath = 4096;

struct Slot {
    std::atomic<int> state{0}; // 0 free, 1 being filled, 2 live
    char path[kMaxTempPath];
};
Slot g_slots[kMaxTemporaries];

int register_temporary(const std::string& path, const std::string& output) {
    if (path.size() >= kMaxTempPath)
        throw InputError(output, "path too long (" + std::to_string(path.size()) + " bytes)");
    for (int i = 0; i < kMaxTemporaries; ++i) {
        int expected = 0;
        if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
        std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
        g_slots[i].state.store(2, std::memory_order_release);
        return i;
    }
    throw InputError(output,
                     "too many outputs at once (at most " + std::to_string(kMaxTemporaries) + ")");
}

void unregister_temporary(int slot) {
    if (slot >= 0) g_slots[slot].state.store(0, std::memory_order_release);
}

extern "C" void remove_temporaries_and_reraise(int sig) {
    const int saved = errno;
    for (Slot& s : g_slots)
        if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
    errno = saved;
    // SA_RESETHAND restored the default action; the signal is blocked until we return, then
    // it ends the process with the conventional status.
    ::raise(sig);
}

// "NAME.tmp.PID" → PID when `entry` is a temporary named after `base`; -1 otherwise.
long temporary_pid(const std::string& entry, const std::string& base) {
    const std::string prefix = base + ".tmp.";
    if (!starts_with(entry, prefix.c_str())) return -1;
    const std::string digits = entry.substr(prefix.size());
    if (digits.empty() || digits.size() > kPidDigits ||
        digits.find_first_not_of("0123456789") != std::string::npos)
        return -1;
    return std::strtol(digits.c_str(), nullptr, 10);
}

// Removes the temporaries of `target` whose writing process no longer exists (a SIGKILL, a
// crash): TARGET.tmp.PID with kill(PID, 0) failing with ESRCH. A process of the same PID in
// another PID namespace sharing the folder is taken as alive (EPERM), which is safe.
void remove_stale_temporaries(const std::string& target) {
    const std::filesystem::path t(target);
    const std::string base = temporary_name(target, 0);
    const std::string name = std::filesystem::path(base).filename().string();
    const std::string stem = name.substr(0, name.size() - std::string(".tmp.0").size());
    const std::string dir = t.has_parent_path() ? t.parent_path().string() : ".";
    std::unique_ptr<DIR, int (*)(DIR*)> d(::opendir(dir.c_str()), ::closedir);
    if (!d) return;
    while (const dirent* e = ::readdir(d.get())) {
        const long pid = temporary_pid(e->d_name, stem);
        if (pid <= 0 || pid == ::getpid()) continue;
        if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
        ::unlink((dir + "/" + e->d_name).c_str());
    }
}

// The identity of an output for check_outputs: the file when it exists, else its resolved
// name.
std::string identity(const OutputPlace& p) {
    if (p.exists) return "inode " + std::to_string(p.dev) + ":" + std::to_string(p.ino);
    return "name " + p.target;
}

void copy_into(const std::string& from, const std::string& path) {
    const int in = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
    if (in < 0)
        throw InputError(path, std::string("cannot reopen the output: ") + std::strerror(errno));
    const int out = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (out < 0) {
        const int err = errno;
        ::close(in);
        throw InputError(path, std::string("cannot open for writing: ") + std::strerror(err));
    }
    char buf[1 << 16];
    int err = 0;
    for (;;) {
        const ssize_t n = ::read(in, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n < 0) err = errno;
            break;
        }
        for (ssize_t done = 0; done < n && err == 0;) {
            const ssize_t w = ::write(out, buf + done, std::size_t(n - done));
            if (w < 0 && errno == EINTR) continue;
            if (w < 0)
                err = errno;
            else
                done += w;
        }
        if (err) break;
    }
    ::close(in);
    if (::close(out) != 0 && err == 0) err = errno;
    if (err) throw InputError(path, std::string("cannot write the output: ") + std::strerror(err));
}

} // namespace

OutputPlace resolve_output(const std::string& path) {
    if (path.empty()) throw InputError("output", "empty path");
    OutputPlace p;
    p.path = path;
    std::string cur = path;
    for (int hops = 0;; ++hops) {
        if (hops > kMaxSymlinks) throw InputError(path, "too many levels of symbolic links");
        const std::filesystem::path fp(cur);
        const std::string name = fp.filename().string();
        if (name.empty() || name == "." || name == "..")
            throw InputError(path, "output path is a folder");
        if (name.size() > kNameMax)
            throw InputError(path, "file name too long (" + std::to_string(name.size()) +
                                       " bytes, at most " + std::to_string(kNameMax) + ")");
        const std::string dir = fp.has_parent_path() ? fp.parent_path().string() : ".";
        char real[PATH_MAX];
        if (!::realpath(dir.c_str(), real)) throw InputError(path, "output folder does not exist");
        const std::string real_dir = real;
        struct stat st {};
        if (starts_with(real_dir + "/", "/proc/")) {
            // A process's descriptor (/dev/stdout → /proc/self/fd/1): its "target" may be a
            // pipe or a deleted file, and the link itself must never be replaced.
            p.in_place = true;
            p.target = cur;
            if (::stat(cur.c_str(), &st) != 0)
                throw InputError(path,
                                 std::string("cannot open for writing: ") + std::strerror(errno));
            break;
        }
        const std::string full = (real_dir == "/" ? "" : real_dir) + "/" + name;
        if (::lstat(full.c_str(), &st) != 0) {
            p.target = full; // a new file
            if (::access(real_dir.c_str(), W_OK) != 0)
                throw InputError(path, "output folder is not writable");
            return p;
        }
        if (S_ISLNK(st.st_mode)) {
            char link[PATH_MAX];
            const ssize_t n = ::readlink(full.c_str(), link, sizeof link - 1);
            if (n < 0) throw InputError(path, "cannot read the symbolic link");
            link[n] = '\0';
            cur = link[0] == '/' ? std::string(link) : real_dir + "/" + link;
            continue;
        }
        if (S_ISDIR(st.st_mode)) throw InputError(path, "output path is a folder");
        p.target = full;
        p.in_place = !S_ISREG(st.st_mode);
        if (!p.in_place && ::access(real_dir.c_str(), W_OK) != 0)
            throw InputError(path, "output folder is not writable");
        break;
    }
    struct stat st {};
    if (::stat(p.target.c_str(), &st) == 0) {
        p.exists = true;
        p.dev = st.st_dev;
        p.ino = st.st_ino;
        if (S_ISDIR(st.st_mode)) throw InputError(path, "output path is a folder");
        if (::access(p.target.c_str(), W_OK) != 0)
            throw InputError(path, "output file is not writable");
    }
    return p;
}

std::string temporary_name(const std::string& target, long pid) {
    const std::filesystem::path t(target);
    std::string name = t.filename().string();
    const std::string suffix = ".tmp." + std::to_string(pid);
    if (name.size() + std::string(".tmp.").size() + kPidDigits > kNameMax) {
        const std::string hash = fnv1a_hex(name);
        name =
            name.substr(0, kNameMax - std::string(".tmp.").size() - kPidDigits - hash.size() - 1) +
            "~" + hash;
    }
    return (t.has_parent_path() ? t.parent_path() / (name + suffix)
                                : std::filesystem::path(name + suffix))
        .string();
}

void check_outputs(const std::vector<NamedOutput>& outputs,
                   const std::vector<std::string>& inputs) {
    std::vector<std::pair<std::string, const NamedOutput*>> seen;
    for (const NamedOutput& o : outputs) {
        if (o.path.empty()) throw InputError(o.option, "empty output path");
        const OutputPlace p = resolve_output(o.path);
        const std::string id = identity(p);
        for (const auto& [other_id, other] : seen)
            if (other_id == id)
                throw InputError(o.path, o.option + " names the same file as " + other->option +
                                             " (" + other->path + ")");
        seen.emplace_back(id, &o);
        if (!p.exists) continue;
        for (const std::string& in : inputs) {
            struct stat st {};
            if (!in.empty() && ::stat(in.c_str(), &st) == 0 && st.st_dev == p.dev &&
                st.st_ino == p.ino && S_ISREG(st.st_mode))
                throw InputError(o.path, o.option + " is one of the run's inputs (" + in + ")");
        }
    }
}

bool writes_stdout(const std::vector<NamedOutput>& outputs) {
    struct stat out {};
    if (::fstat(STDOUT_FILENO, &out) != 0) return false;
    for (const NamedOutput& o : outputs) {
        struct stat st {};
        if (!o.path.empty() && ::stat(o.path.c_str(), &st) == 0 && st.st_dev == out.st_dev &&
            st.st_ino == out.st_ino)
            return true;
    }
    return false;
}

void install_interrupt_cleanup() {
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::sigaction(sig, &sa, nullptr);
}

PendingFile::PendingFile(std::string path, InPlace in_place) : place_(resolve_output(path)) {
    if (place_.in_place && in_place == InPlace::stream) {
        tmp_ = place_.path;
        return;
    }
    if (place_.in_place) {
        // Beside a device or a descriptor there is no folder of ours: $TMPDIR, with a counter
        // that keeps the temporaries of several in-place outputs of one run apart.
        static std::atomic<int> counter{0};
        std::error_code ec;
        std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
        if (ec) dir = "/tmp";
        place_.target = (dir / ("texsim-in-place-" + std::to_string(counter++))).string();
    }
    remove_stale_temporaries(place_.target);
    tmp_ = temporary_name(place_.target, ::getpid());
    slot_ = register_temporary(tmp_, place_.path);
    temporary_ = true;
}

PendingFile::~PendingFile() {
    if (temporary_ && !published_) ::unlink(tmp_.c_str());
    unregister_temporary(slot_);
}

void PendingFile::publish() {
    if (published_) return;
    if (temporary_ && place_.in_place) {
        copy_into(tmp_, place_.path);
        ::unlink(tmp_.c_str());
    } else if (temporary_ && std::rename(tmp_.c_str(), place_.target.c_str()) != 0) {
        const int err = errno;
        throw InputError(place_.path, std::string("cannot move the finished file into place: ") +
                                          std::strerror(err));
    }
    published_ = true;
}

void write_outputs(const std::vector<OutputText>& files) {
    std::vector<std::unique_ptr<PendingFile>> pending;
    for (const OutputText& f : files) {
        pending.push_back(std::make_unique<PendingFile>(f.path));
        std::ofstream out(pending.back()->tmp(), std::ios::binary);
        if (!out) throw InputError(f.path, "cannot create the file");
        out << f.text;
        out.close();
        if (!out) throw InputError(f.path, "cannot write the file");
    }
    // Copies into devices first (they can fail), as run_frame does.
    for (auto& p : pending)
        if (p->publishes_by_copy()) p->publish();
    for (auto& p : pending) p->publish();
}

} // namespace texsim
