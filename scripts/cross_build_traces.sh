#!/usr/bin/env bash
# Traces must be bit-identical whatever the compiler and optimisation level (SPEC §7): renders
# every regression scene with each build's texsim and diffs the traces pairwise against the
# first build's, with the timing model on (its per-pixel cycles come from the functional fast
# path, whose vector kernel each build compiles).
#   scripts/cross_build_traces.sh BUILD_A BUILD_B [BUILD_C ...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: $0 BUILD_A BUILD_B [...]" >&2; exit 2; }
ref=$1
shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
for scene in scenes/regress/*.json; do
  name=$(basename "$scene" .json)
  "$ref/sim/texsim" trace "$scene" -o "$tmp/$name.ref.trace" --timing --quiet > /dev/null
  for b in "$@"; do
    "$b/sim/texsim" trace "$scene" -o "$tmp/$name.other.trace" --timing --quiet > /dev/null
    if "$b/sim/texsim" diff "$tmp/$name.ref.trace" "$tmp/$name.other.trace" > "$tmp/diff.txt"; then
      echo "$name: $ref and $b give identical traces"
    else
      cat "$tmp/diff.txt"
      echo "$name: $ref and $b DIFFER" >&2
      status=1
    fi
  done
done
exit $status
