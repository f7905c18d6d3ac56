#!/usr/bin/env bash
# Area of the RTL stages (rtl/, docs/rtl.md): Yosys synthesizes each stage to its generic cells
# (`synth; stat`) at the knobs of a configuration, its ROMs written by the model (rtl_roms).
# Prints one line per stage: name, cells, flip-flops.
#   scripts/rtl_area.sh [BUILD_DIR] [CONFIG.json] [STAGE...]
# CONFIG: a hardware configuration (docs/configuration.md); none or '-': the default knobs.
# STAGE: perspective, lod, trilinear, address, contour (default: the five), or persp_lod (the
# first two chained through a FIFO), or addr_filter (the address stage → texel memory port →
# trilinear).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
config=${2:--}
shift $(($# < 2 ? $# : 2))
stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(perspective lod trilinear address contour)
roms="$build/rtl/rtl_roms"
[ -x "$roms" ] || { echo "rtl_area.sh: $roms not built (cmake --build $build --target rtl_roms)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
src=$(pwd)/rtl
cfg=$config
[ "$config" = - ] || cfg=$(realpath "$config")
"$roms" scenes/regress/plane_checker.json "$cfg" "$work"
for stage in "${stages[@]}"; do
  # Each design's files, as rtl/CMakeLists.txt's rtl_sources_STAGE.
  case "$stage" in
    perspective|lod|trilinear|address|contour) files="$src/common/texsim_pipe_control.sv $src/$stage/texsim_$stage.sv" ;;
    persp_lod) files="$src/common/texsim_pipe_control.sv $src/common/texsim_fifo.sv
      $src/perspective/texsim_perspective.sv $src/lod/texsim_lod.sv $src/chain/texsim_persp_lod.sv" ;;
    addr_filter) files="$src/common/texsim_pipe_control.sv $src/common/texsim_fifo.sv
      $src/address/texsim_address.sv $src/trilinear/texsim_trilinear.sv $src/chain/texsim_addr_filter.sv" ;;
    *) echo "rtl_area.sh: no design '$stage' (perspective, lod, trilinear, address, contour, persp_lod, addr_filter)" >&2; exit 2 ;;
  esac
  files=$(echo $files)
  # The design reads its ROM file relative to the working directory, as under Verilator.
  (cd "$work" && yosys -q -p "read_verilog -sv -defer $files; $(cat $stage.ys);
    hierarchy -top texsim_$stage; synth -flatten -top texsim_$stage;
    tee -q -o $stage.stat stat" > yosys.log 2>&1) ||
    { cat "$work/yosys.log" >&2; echo "rtl_area.sh: yosys failed ($stage)" >&2; exit 1; }
  cells=$(awk '/Number of cells:/ {print $4}' "$work/$stage.stat" | tail -1)
  flops=$(awk '/\$_(S|A)?DFF/ {n += $2} END {print n + 0}' "$work/$stage.stat")
  printf '%s %s %s\n' "$stage" "$cells" "$flops"
done
