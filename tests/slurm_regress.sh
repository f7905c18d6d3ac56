#!/usr/bin/env bash
# `texsim regress` on a real single-node Slurm (docs/regression.md "Slurm"): starts munged,
# slurmctld and slurmd from Debian's packages with their key, config and state in a temporary
# folder, runs the golden manifest plus a sharded item (3 row bands) and one slow item locally
# (--jobs 2) and as a Slurm job array, kills the slow item's Slurm task mid-run (scancel) and
# checks that it was run again, that every item passed in both runs with byte-equal traces, and
# that --rerun-failed keeps what passed; then runs a sweep locally and with --slurm (a task per
# point), kills one point's task mid-run, and checks both write the same bytes. Stops the
# daemons by the PIDs it started.
#   tests/slurm_regress.sh TEXSIM WORK_DIR   (from the source folder, as root)
# Exit 77 (CTest: skipped) when not root or Slurm is not installed, unless
# TEXSIM_REQUIRE_SLURM=1 (CI), where that is a failure.
set -euo pipefail
texsim=$1 work=$2

skip() {
    if [ "${TEXSIM_REQUIRE_SLURM:-0}" = 1 ]; then
        echo "slurm test: $1 (TEXSIM_REQUIRE_SLURM=1)" >&2
        exit 1
    fi
    echo "slurm test skipped: $1" >&2
    exit 77
}
[ "$(id -u)" -eq 0 ] || skip "needs root (slurmd runs the tasks as root)"
for b in munged slurmctld slurmd sbatch squeue scancel sinfo; do
    command -v "$b" > /dev/null || skip "$b not installed (scripts/setup.sh installs Slurm)"
done

rm -rf "$work"
mkdir -p "$work/munge" "$work/spool" "$work/state" "$work/log"
chmod 700 "$work/munge"
pids=()
cleanup() {
    # A texsim left waiting on sbatch would outlive the daemons: its children go first.
    for p in "${pids[@]}"; do pkill -P "$p" 2> /dev/null || true; done
    for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
    for p in "${pids[@]}"; do
        for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
        kill -9 "$p" 2> /dev/null || true
    done
}
trap cleanup EXIT

dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged -F --force -S "$work/munge/socket" --key-file="$work/munge/munge.key" \
       --log-file="$work/log/munged.log" --pid-file="$work/munge/munged.pid" \
       --seed-file="$work/munge/seed" > "$work/log/munged.out" 2>&1 &
pids+=($!)

host=$(hostname -s)
port=$((20000 + $$ % 20000))
mem=$(awk '/MemTotal/ { print int($2 / 1024 / 2) }' /proc/meminfo)
cat > "$work/slurm.conf" << EOF
ClusterName=texsim-test
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
AuthInfo=socket=$work/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
PlugStackConfig=/dev/null
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf
for _ in $(seq 50); do [ -S "$work/munge/socket" ] && break; sleep 0.1; done
slurmctld -D -i -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 300); do
    [ "$(sinfo -h -o %t 2> /dev/null)" = idle ] && break
    sleep 0.1
done
[ "$(sinfo -h -o %t)" = idle ] || { cat "$work/log/"*.log >&2; echo "Slurm did not come up" >&2; exit 1; }

# Checks that FILE has a line matching PATTERN; prints FILE when not, so that a failure says why.
expect() {
    grep -q -- "$2" "$1" || { echo "slurm test: no line '$2' in $1:" >&2; cat "$1" >&2; exit 1; }
}

# Kills (SIGKILL, every step) the first task of job NAME whose id matches the regex PATTERN once
# Slurm reports it running and its batch step has started: its Slurm log LOG_DIR/slurm-ID.log
# exists and, when given, so does the file STARTED (written by the task itself). A signal sent
# while Slurm still launches the step can be lost, and the task would then run to its end.
# Polls every 50 ms for up to a minute; prints the task's id.
#   kill_when_running NAME PATTERN LOG_DIR [STARTED]
kill_when_running() {
    local task
    for _ in $(seq 1200); do
        task=$(squeue -h -t R -n "$1" -o %i | grep -m 1 -- "$2" || true)
        if [ -n "$task" ] && [ -e "$3/slurm-$task.log" ] && { [ -z "${4:-}" ] || [ -e "$4" ]; }; then
            scancel --signal=KILL --full "$task" ||
                { echo "task $task of $1 ended before it could be killed" >&2; exit 1; }
            echo "$task"
            return
        fi
        sleep 0.05
    done
    echo "no task of $1 matching '$2' ever ran" >&2
    exit 1
}

# The golden manifest's items, and a slow item (a larger frame) whose Slurm task is killed.
# About a second in Release (several under the sanitizers): the test kills it the moment Slurm
# reports it running, polling every 50 ms.
slow_expected=$work/slow.trace.zst
"$texsim" trace scenes/regress/plane_contour.json -o "$slow_expected" --timing --quiet \
    --resolution 960x720 > /dev/null
python3 - "$work/manifest.json" "$PWD" "$slow_expected" << 'EOF'
import json, sys
out, src, slow = sys.argv[1:]
m = json.load(open(f"{src}/tests/golden/manifest.json"))
for it in m["items"]:
    it["scene"] = f"{src}/scenes/regress/{it['name']}.json"
    it["expected"] = f"{src}/tests/golden/{it['name']}.trace"
# The volume scene again as a sharded item: 3 row bands, 3 array tasks, joined.
m["items"].append({"name": "sharded", "scene": f"{src}/scenes/regress/tomography.json",
                   "expected": f"{src}/tests/golden/tomography.trace", "args": ["--timing"],
                   "shards": 3})
m["items"].append({"name": "slow", "scene": f"{src}/scenes/regress/plane_contour.json",
                   "expected": slow, "args": ["--timing", "--resolution", "960x720"]})
json.dump(m, open(out, "w"), indent=2)
EOF
items=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['items']))" "$work/manifest.json")
# Task indices: one per item, the sharded item's three (it is second to last), the slow one last.
slow_index=$((items + 1))

"$texsim" regress "$work/manifest.json" --out "$work/local" --jobs 2 > "$work/local.out"

"$texsim" regress "$work/manifest.json" --out "$work/slurm" --slurm > "$work/slurm.out" &
regress_pid=$!
pids+=("$regress_pid")
# The slow task has started its trace once that trace's log exists (several seconds to go).
killed=$(kill_when_running texsim-regress "_${slow_index}\$" "$work/slurm/logs" \
    "$work/slurm/logs/slow.trace.log")
wait "$regress_pid"

# Every item passed in both runs, the killed one on its second attempt, and equal traces.
expect "$work/local/summary.txt" "^$items items: $items passed, 0 failed, 0 errors"
expect "$work/slurm/summary.txt" "^$items items: $items passed, 0 failed, 0 errors; 1 retried"
expect "$work/slurm/summary.txt" "^slow pass attempts 2"
expect "$work/slurm/summary.txt" "^sharded pass attempts 1: traces equal (3 bands joined)"
ls "$work/slurm/results/sharded.band-"{0,1,2}.json > /dev/null
expect "$work/slurm/junit.xml" "tests=\"$items\" failures=\"0\" errors=\"0\""
for t in "$work/local/traces/"*.trace.zst; do
    cmp "$t" "$work/slurm/traces/$(basename "$t")"
done
# Only what did not pass is run again.
"$texsim" regress "$work/manifest.json" --out "$work/slurm" --slurm --rerun-failed > /dev/null
expect "$work/slurm/summary.txt" "0 retried; $items kept from the previous run"
# A submission Slurm refuses is an error (exit 2), not tasks to retry.
status=0
"$texsim" regress "$work/manifest.json" --out "$work/refused" --slurm \
    --sbatch-args "--partition=no_such_partition" > /dev/null 2> "$work/refused.err" || status=$?
# (A failed `[ ]` before `&&` would not stop the script under set -e: two checks.)
[ "$status" -eq 2 ] || { echo "slurm test: a refused submission exited $status, not 2" >&2; exit 1; }
expect "$work/refused.err" "the job array was not submitted"

# A sweep's points as one job array, one point's task killed mid-run (scancel) and run again in
# a second round: the same sweep.csv and sweep.svg as the local sweep.
sweep=(sweep scenes/plane_checker.json --vary memory.latency=0,50,400)
"$texsim" "${sweep[@]}" -o "$work/sweep-local" --jobs 2 > /dev/null 2>&1
"$texsim" "${sweep[@]}" -o "$work/sweep-slurm" --slurm > /dev/null 2> "$work/sweep-slurm.err" &
sweep_pid=$!
pids+=("$sweep_pid")
killed_point=$(kill_when_running texsim-sweep "" "$work/sweep-slurm/logs")
wait "$sweep_pid"
expect "$work/sweep-slurm.err" "sweep: Slurm round 1: 2/3 points done"
expect "$work/sweep-slurm.err" "sweep: Slurm round 2: 1/1 points done"
cmp "$work/sweep-local/sweep.csv" "$work/sweep-slurm/sweep.csv"
cmp "$work/sweep-local/sweep.svg" "$work/sweep-slurm/sweep.svg"
echo "slurm regression: $items items (one in 3 bands), task $killed killed and run again;" \
     "a 3-point sweep equal to the local one, its task $killed_point killed and run again"
rm -rf "$work"
