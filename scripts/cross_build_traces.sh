#!/usr/bin/env bash
# Traces must be bit-identical whatever the compiler, optimisation level and SIMD target (SPEC
# §7): renders every regression scene with each build's texsim on each SIMD target that build
# and this CPU have (texsim info lists them; the portable EMU128 is always one), and diffs each
# trace against the first build's on its default target, with the timing model on (its
# per-pixel cycles come from the functional colour path's lane code).
#   scripts/cross_build_traces.sh BUILD_A BUILD_B [BUILD_C ...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { echo "usage: $0 BUILD_A BUILD_B [...]" >&2; exit 2; }
ref=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The SIMD targets of a build on this CPU, from the last line of `texsim info`.
targets() {
  "$1/sim/texsim" info scenes/regress/plane_checker.json |
    sed -n 's/^SIMD target .* (this CPU and binary: \([^;]*\);.*/\1/p' | tr -d ','
}
status=0
compared=0
for scene in scenes/regress/*.json; do
  name=$(basename "$scene" .json)
  "$ref/sim/texsim" trace "$scene" -o "$tmp/$name.ref.trace" --timing --quiet > /dev/null
  for b in "$@"; do
    for t in $(targets "$b"); do
      "$b/sim/texsim" --simd "$t" trace "$scene" -o "$tmp/$name.other.trace" --timing --quiet > /dev/null
      if "$b/sim/texsim" diff "$tmp/$name.ref.trace" "$tmp/$name.other.trace" > "$tmp/diff.txt"; then
        echo "$name: $ref and $b on $t give identical traces"
      else
        cat "$tmp/diff.txt"
        echo "$name: $ref and $b on $t DIFFER" >&2
        status=1
      fi
      compared=$((compared + 1))
    done
  done
done
echo "cross-build traces: $compared compared"
exit $status
