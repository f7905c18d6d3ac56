#!/usr/bin/env bash
# Area of the RTL stages (rtl/, docs/rtl.md): Yosys synthesizes each stage to its generic cells
# (`synth; stat`) at the knobs of a configuration, its ROMs written by the model (rtl_roms).
# Prints one line per stage: name, cells, flip-flops.
#   scripts/rtl_area.sh [BUILD_DIR] [CONFIG.json] [STAGE...]
# CONFIG: a hardware configuration (docs/configuration.md); none or '-': the default knobs.
# STAGE: perspective, lod (default: both).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
config=${2:--}
shift $(($# < 2 ? $# : 2))
stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(perspective lod)
roms="$build/rtl/rtl_roms"
[ -x "$roms" ] || { echo "rtl_area.sh: $roms not built (cmake --build $build --target rtl_roms)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
src=$(pwd)/rtl
cfg=$config
[ "$config" = - ] || cfg=$(realpath "$config")
"$roms" scenes/regress/plane_checker.json "$cfg" "$work"
for stage in "${stages[@]}"; do
  [ -f "$src/$stage/texsim_$stage.sv" ] || { echo "rtl_area.sh: no stage '$stage' (rtl/$stage/texsim_$stage.sv)" >&2; exit 2; }
  # The design reads its ROM file relative to the working directory, as under Verilator.
  files="$src/common/texsim_pipe_control.sv $src/$stage/texsim_$stage.sv"
  (cd "$work" && yosys -q -p "read_verilog -sv -defer $files; $(cat $stage.ys);
    hierarchy -top texsim_$stage; synth -flatten -top texsim_$stage;
    tee -q -o $stage.stat stat" > yosys.log 2>&1) ||
    { cat "$work/yosys.log" >&2; echo "rtl_area.sh: yosys failed ($stage)" >&2; exit 1; }
  cells=$(awk '/Number of cells:/ {print $4}' "$work/$stage.stat" | tail -1)
  flops=$(awk '/\$_(S|A)?DFF/ {n += $2} END {print n + 0}' "$work/$stage.stat")
  printf '%s %s %s\n' "$stage" "$cells" "$flops"
done
