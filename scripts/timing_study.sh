#!/usr/bin/env bash
# The timing study (docs/timing.md, "Study"): latency hiding by fragment FIFO depth at a
# 200-cycle memory, and texel-cache hit rate and bytes per pixel for every layout × raster
# order × cache size, on scenes/plane_checker.json and scenes/plane_mips.json at full
# resolution. Writes docs/timing_study.md and docs/img/timing_*.svg.
#   scripts/timing_study.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
"$build/sim/texsim" timing-study scenes/plane_checker.json scenes/plane_mips.json \
  --markdown docs/timing_study.md --images docs/img --image-link img
