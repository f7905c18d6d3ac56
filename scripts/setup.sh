#!/usr/bin/env bash
# Installs texsim's build and test dependencies from Debian 12 packages (SPEC §2).
# Safe to run again: apt-get skips what is already installed.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang libclang-rt-14-dev            # clang build, sanitizers and libFuzzer
  libopenimageio-dev openimageio-tools # image I/O, EXR output, TextureSystem; tools: oiiotool, idiff
  libopenexr-dev libimath-dev
  libembree-dev libtbb-dev
  libglm-dev nlohmann-json3-dev libcli11-dev doctest-dev
  libhwy-dev                          # Google Highway: the stages' SIMD lanes, runtime dispatch
  verilator                           # rtl/: the DPI-C scoreboard and the RTL co-simulation
  yosys                               # rtl/: area of the RTL stages (scripts/rtl_area.sh)
  libzstd-dev zstd                    # .zst traces; the zstd CLI checks them independently
  libsquish-dev                       # BC1/BC3: the reference decoder, the tests' DDS files
  slurmctld slurmd slurm-client munge # texsim regress --slurm; the slurm test starts its own
  gtkwave                             # opens the timing model's VCD waveforms; vcd2fst checks them
  python3-openvdb dcmtk               # tests write the .vdb and DICOM volume files they load
)

if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${packages[@]}"
