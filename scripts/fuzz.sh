#!/usr/bin/env bash
# Runs each libFuzzer target of a -DTEXSIM_FUZZ=ON build for a bounded time on a copy of its
# seed corpus (fuzz/corpus/TARGET; the corpus in the tree is never modified) and fails on any
# finding: a crash, an exception other than texsim::InputError, a sanitizer report, a leak, a
# timeout or running out of memory. Reproducers are kept in BUILD_DIR/fuzz-findings/.
#
#   scripts/fuzz.sh BUILD_DIR SECONDS      e.g. scripts/fuzz.sh build-fuzz 60
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 BUILD_DIR SECONDS" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
seconds=$2
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
findings="$build/fuzz-findings"
mkdir -p "$findings"

# OpenImageIO 2.4 keeps a per-thread error string after a failed open: the suppressions of the
# test suite (tests/lsan.supp) apply here too.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/lsan.supp:fast_unwind_on_malloc=0:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

status=0
for target in scene trace; do
  bin="$build/fuzz/fuzz_$target"
  if [ ! -x "$bin" ]; then
    echo "fuzz.sh: $bin not built (cmake -DTEXSIM_FUZZ=ON, target fuzz_$target)" >&2
    exit 2
  fi
  corpus="$work/corpus-$target"
  cp -r "$root/fuzz/corpus/$target" "$corpus"
  dict=()
  [ -f "$root/fuzz/$target.dict" ] && dict=("-dict=$root/fuzz/$target.dict")
  echo "== fuzz_$target: ${seconds} s"
  if ! (cd "$work" && "$bin" "${dict[@]}" -max_total_time="$seconds" -timeout=20 \
          -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
          -artifact_prefix="$work/fuzz_$target-" "$corpus" 2>&1 | tail -n 40); then
    status=1
  fi
  # Any artifact (crash-, leak-, timeout-, oom-) is a finding, whatever the exit status said.
  if compgen -G "$work/fuzz_$target-*" >/dev/null; then
    cp "$work"/fuzz_"$target"-* "$findings"/
    echo "fuzz_$target: FINDING, reproducers in $findings:" >&2
    ls "$findings" >&2
    status=1
  fi
done
[ "$status" -eq 0 ] && echo "fuzz.sh: no findings"
exit "$status"
