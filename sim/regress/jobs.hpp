// Processes and Slurm job arrays for the commands that farm work out as tasks (`texsim regress`,
// `texsim sweep --slurm`; docs/regression.md): a task is this texsim binary run again with the
// task's index, and its result a file it publishes whole, so the caller can tell a finished
// task from one that was killed.
#pragma once

#include <cstddef>
#include <string>
#include <sys/types.h>
#include <vector>

namespace texsim::jobs {

// This executable, for the tasks it starts (locally or through sbatch).
std::string self_path();

// Starts argv with stdin from /dev/null and stdout and stderr into `log`, killed if this
// process dies (PR_SET_PDEATHSIG); its pid, or -1 if it could not start.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log);
// A waitpid status as a shell gives it (128 + N for signal N).
int shell_status(int status);
// Waits for `pid`; its shell_status, −1 if waitpid fails.
int wait_for(pid_t pid);

// One job array, `sbatch --wait --parsable --job-name=NAME --array=INDICES`, each task running
// `argv` with every argument equal to kTaskId replaced by the task's $SLURM_ARRAY_TASK_ID; the
// tasks' logs are LOG_DIR/slurm-JOB_TASK.log and sbatch's own LOG_DIR/sbatch-ROUND.log.
// Returns once every task ended; InputError if sbatch cannot run or Slurm refuses the array.
inline constexpr const char* kTaskId = "$SLURM_ARRAY_TASK_ID";
struct SlurmArray {
    std::string job_name;
    std::vector<std::size_t> indices;
    std::vector<std::string> argv;
    std::string log_dir;
    std::string sbatch_args; // extra sbatch options, split at spaces (resources per task)
    int round = 1;
};
// sbatch's exit status.
int run_slurm_array(const SlurmArray& a);

} // namespace texsim::jobs
