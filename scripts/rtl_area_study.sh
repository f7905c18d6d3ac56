#!/usr/bin/env bash
# Area of the RTL perspective stage by knob value (docs/rtl.md): scripts/rtl_area.sh at the
# default knobs and at each value below of one knob at a time, real Yosys synthesis each time.
# Prints a markdown table.
#   scripts/rtl_area_study.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# One knob at a time around the defaults (include/texsim/config.hpp); the defaults are the
# first row.
points=(
  "persp.coef_bits=24,40,48"
  "persp.seed_index_bits=4,10"
  "persp.seed_bits=6,14"
  "persp.newton_steps=0,1,3"
  "persp.recip_frac_bits=16,24"
  "persp.uv_frac_bits=4"
  "timing.mul_latency=1"
)
echo "| knob | value | cells | flip-flops |"
echo "|---|---|---|---|"
read -r _ cells flops < <(scripts/rtl_area.sh "$build")
echo "| (defaults) | — | $cells | $flops |"
for p in "${points[@]}"; do
  knob=${p%%=*}
  group=${knob%%.*}
  key=${knob#*.}
  for v in ${p#*=}; do
    v=${v//,/ }
    for value in $v; do
      printf '{ "%s": { "%s": %s } }\n' "$group" "$key" "$value" > "$work/config.json"
      read -r _ cells flops < <(scripts/rtl_area.sh "$build" "$work/config.json")
      echo "| \`$knob\` | $value | $cells | $flops |"
    done
  done
done
