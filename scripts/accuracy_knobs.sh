# shellcheck shell=bash
# The knobs of the accuracy study (docs/accuracy.md), sourced by scripts/accuracy_study.sh and
# scripts/area_study.sh so that both sweep the same values.
# shellcheck disable=SC2034 # used by the scripts that source this file
# One knob at a time; every list holds the knob's default (config.hpp).
knobs=(
  "persp.coef_bits=20,24,28,32,40,48"
  "persp.seed_index_bits=2,3,4,5,7,10"
  "persp.seed_bits=4,6,8,10,14"
  "persp.newton_steps=0,1,2,3"
  "persp.recip_frac_bits=12,16,20,24,32"
  "persp.uv_frac_bits=4,6,8"
  "lod.log2_table_bits=1,2,3,4,6,8"
  "lod.log2_interpolate=0,1"
  "lod.log2_frac_bits=4,6,8,10,12,16"
  "lod.lambda_frac_bits=2,4,6,8"
  "lod.distance=z,exact"
  "lod.footprint=vulkan,paper"
  "address.subtexel_bits=2,4,6,8"
  "trilinear.guard_bits=0,1,2,4,8"
  "contour.frac_bits=8,10,12,16"
  "volume.cordic_iterations=4,8,12,16,24"
  "volume.angle_frac_bits=8,12,16,20,24"
  "volume.coord_frac_bits=8,12,16,20,24"
)
