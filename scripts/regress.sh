#!/usr/bin/env bash
# Regression: regenerates the stage traces of the regression scenes (scenes/regress/*.json)
# with the texsim in BUILD_DIR (timing model on: the per-pixel `timing` records carry its
# cycles) and diffs them against the golden traces in tests/golden/.
#   scripts/regress.sh [BUILD_DIR]            check (exit 1 on any difference)
#   scripts/regress.sh [BUILD_DIR] --refresh  rewrite tests/golden/ on purpose; commit the
#                                             result saying why the bits moved
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
mode=${2:-check}
texsim="$build/sim/texsim"
out="$build/regress"
mkdir -p "$out" tests/golden
status=0
for scene in scenes/regress/*.json; do
  name=$(basename "$scene" .json)
  "$texsim" trace "$scene" -o "$out/$name.trace" --timing --check --quiet
  if [ "$mode" = "--refresh" ]; then
    cp "$out/$name.trace" "tests/golden/$name.trace"
    echo "refreshed tests/golden/$name.trace"
  elif ! "$texsim" diff "tests/golden/$name.trace" "$out/$name.trace"; then
    echo "REGRESSION: $name differs from its golden trace" >&2
    status=1
  fi
done
exit $status
