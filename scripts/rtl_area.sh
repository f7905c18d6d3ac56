#!/usr/bin/env bash
# Area of the RTL stages (rtl/, docs/rtl.md): Yosys synthesizes each stage to its generic cells
# (`synth; stat`) at the knobs of a configuration, its ROMs written by the model (rtl_roms).
# Prints one line per stage: name, cells, flip-flops.
#   scripts/rtl_area.sh [BUILD_DIR] [CONFIG.json]
# CONFIG: a hardware configuration (docs/configuration.md); none: the default knobs.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
config=${2:--}
roms="$build/rtl/rtl_roms"
[ -x "$roms" ] || { echo "rtl_area.sh: $roms not built (cmake --build $build --target rtl_roms)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
src=$(pwd)/rtl
cfg=$config
[ "$config" = - ] || cfg=$(realpath "$config")
"$roms" scenes/regress/plane_checker.json "$cfg" "$work/perspective_seeds.hex" "$work/params.ys"
# The design reads its ROM file relative to the working directory, as under Verilator.
(cd "$work" && yosys -q -p "read_verilog -sv -defer $src/perspective/texsim_perspective.sv;
  $(cat params.ys); hierarchy -top texsim_perspective; synth -top texsim_perspective;
  tee -q -o stat.txt stat" > yosys.log 2>&1) ||
  { cat "$work/yosys.log" >&2; echo "rtl_area.sh: yosys failed" >&2; exit 1; }
cells=$(awk '/Number of cells:/ {print $4}' "$work/stat.txt" | tail -1)
flops=$(awk '/\$_(S|A)?DFF/ {n += $2} END {print n + 0}' "$work/stat.txt")
printf 'perspective %s %s\n' "$cells" "$flops"
