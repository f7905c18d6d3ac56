// Task processes and Slurm job arrays (jobs.hpp).
#include "regress/jobs.hpp"

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "texsim/error.hpp"

namespace texsim::jobs {

namespace {

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::vector<std::string> split_spaces(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

} // namespace

std::string self_path() {
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw InputError("/proc/self/exe", "cannot find the texsim binary: " + ec.message());
    return p.string();
}

pid_t spawn(const std::vector<std::string>& argv_s, const std::string& log) {
    std::vector<char*> argv;
    std::vector<std::string> copy = argv_s;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        // A task killed mid-run takes its trace with it (and a killed collector its tasks), so
        // no orphan writes an output the retry writes too.
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        const int in = ::open("/dev/null", O_RDONLY);
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || fd < 0) ::_exit(126);
        ::dup2(in, 0);
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::execvp(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

int shell_status(int st) {
    if (WIFEXITED(st)) return WEXITSTATUS(st);
    if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
    return -1;
}

int wait_for(pid_t pid) {
    int st = 0;
    while (::waitpid(pid, &st, 0) < 0)
        if (errno != EINTR) return -1;
    return shell_status(st);
}

int run_slurm_array(const SlurmArray& a) {
    std::string indices;
    for (const std::size_t i : a.indices)
        indices += (indices.empty() ? "" : ",") + std::to_string(i);
    std::string wrap;
    for (const std::string& arg : a.argv)
        wrap += (wrap.empty() ? "" : " ") +
                (arg == kTaskId ? "\"" + std::string(kTaskId) + "\"" : shell_quote(arg));
    std::vector<std::string> argv{"sbatch",
                                  "--wait",
                                  "--parsable",
                                  "--job-name=" + a.job_name,
                                  "--array=" + indices,
                                  "--output=" + a.log_dir + "/slurm-%A_%a.log"};
    for (const std::string& s : split_spaces(a.sbatch_args)) argv.push_back(s);
    argv.push_back("--wrap=" + wrap);
    const std::string log = a.log_dir + "/sbatch-" + std::to_string(a.round) + ".log";
    const pid_t pid = spawn(argv, log);
    if (pid < 0) throw InputError("sbatch", "cannot start: " + std::string(std::strerror(errno)));
    const int status = wait_for(pid);
    if (status == 127 || status == 126)
        throw InputError("sbatch", "could not run sbatch (is Slurm installed?); see " + log);
    // --parsable prints the job id first once the array is submitted; anything else is a
    // refused submission (a bad --sbatch-args, no such partition), not a task to retry.
    std::ifstream submitted(log);
    std::string first;
    std::getline(submitted, first);
    if (first.empty() || !std::isdigit(static_cast<unsigned char>(first[0])))
        throw InputError("sbatch", "the job array was not submitted: " + first + " (" + log + ")");
    return status;
}

} // namespace texsim::jobs
