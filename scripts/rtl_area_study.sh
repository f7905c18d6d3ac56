#!/usr/bin/env bash
# Area of an RTL stage by knob value (docs/rtl.md): scripts/rtl_area.sh at the default knobs and
# at each value below of one knob at a time, real Yosys synthesis each time. Prints a markdown
# table.
#   scripts/rtl_area_study.sh [BUILD_DIR] [STAGE]
# STAGE: perspective (the default), lod, trilinear, address or contour.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
stage=${2:-perspective}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# One knob at a time around the defaults (include/texsim/config.hpp); the defaults are the
# first row. A knob with named choices takes its name in quotes.
case "$stage" in
  perspective)
    points=(
      "persp.coef_bits=24,40,48"
      "persp.seed_index_bits=4,10"
      "persp.seed_bits=6,14"
      "persp.newton_steps=0,1,3"
      "persp.recip_frac_bits=16,24"
      "persp.uv_frac_bits=4"
      "timing.mul_latency=1"
    ) ;;
  lod)
    points=(
      "lod.log2_table_bits=3,8,10"
      "lod.log2_interpolate=0"
      "lod.log2_frac_bits=8,16"
      "lod.lambda_frac_bits=4"
      "lod.distance=\"exact\""
      "timing.mul_latency=1"
    ) ;;
  trilinear)
    # timing.filter_latency 1 is not built (docs/rtl.md).
    points=(
      "trilinear.guard_bits=0,2,8"
      "address.subtexel_bits=4,6"
      "lod.lambda_frac_bits=4"
      "timing.filter_latency=2,6"
      "timing.bilinear_units=2"
    ) ;;
  address)
    points=(
      "address.subtexel_bits=4,6"
      "address.layout=\"row_major\",\"tiled\""
      "timing.address_latency=3,4"
    ) ;;
  contour)
    points=(
      "contour.frac_bits=8,16"
      "trilinear.guard_bits=0,8"
      "contour.gamma=\"linear\""
      "timing.mul_latency=1,5"
    ) ;;
  *) echo "rtl_area_study.sh: no stage '$stage' (perspective, lod, trilinear, address, contour)" >&2; exit 2 ;;
esac
echo "| knob | value | cells | flip-flops |"
echo "|---|---|---|---|"
read -r _ cells flops < <(scripts/rtl_area.sh "$build" - "$stage")
echo "| (defaults) | — | $cells | $flops |"
for p in "${points[@]}"; do
  knob=${p%%=*}
  group=${knob%%.*}
  key=${knob#*.}
  for value in ${p#*=}; do
    value=${value//,/ }
    for v in $value; do
      printf '{ "%s": { "%s": %s } }\n' "$group" "$key" "$v" > "$work/config.json"
      read -r _ cells flops < <(scripts/rtl_area.sh "$build" "$work/config.json" "$stage")
      echo "| \`$knob\` | ${v//\"/} | $cells | $flops |"
    done
  done
done
