# rtl/: SystemVerilog beside the model, compiled by Verilator (Debian's verilator, installed by
# scripts/setup.sh). tb/tb_scoreboard.sv imports the model through DPI-C (the C API,
# include/texsim/texsim.h; docs/c_api.md).
find_package(verilator 5 REQUIRED HINTS $ENV{VERILATOR_ROOT})

add_executable(tb_scoreboard tb/tb_scoreboard_main.cpp)
verilate(tb_scoreboard SOURCES tb/texsim_dpi.sv tb/tb_scoreboard.sv TOP_MODULE tb_scoreboard
         PREFIX Vtb_scoreboard VERILATOR_ARGS -Wall)
target_link_libraries(tb_scoreboard PRIVATE texsim_c)
# Verilator's generated C++ is not written for -Wextra -Werror.
target_compile_options(tb_scoreboard PRIVATE -Wno-error -Wno-unused-parameter)

# The scoreboard on the regression scenes whose planes have texture stages (the exit status and
# the report both count, so a sanitizer's report after the last line fails); a scene that
# cannot be read stops it with the model's message.
foreach(name plane_checker plane_mips two_ellipsoids)
  add_test(NAME rtl.dpi_scoreboard.${name}
           COMMAND sh -c "\"$1\" +scene=scenes/regress/${name}.json > \"$2\" 2>&1; rc=$?; cat \"$2\"; [ $rc -eq 0 ] && grep -q 'tb_scoreboard: [1-9][0-9]* pixels checked, 0 mismatches' \"$2\""
                   sh $<TARGET_FILE:tb_scoreboard> ${CMAKE_CURRENT_BINARY_DIR}/${name}.out
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(rtl.dpi_scoreboard.${name} PROPERTIES LABELS rtl)
endforeach()
add_test(NAME rtl.dpi_scoreboard.bad_scene
         COMMAND sh -c "! \"$1\" +scene=scenes/regress/no_such.json > err.txt 2>&1 && grep -q 'no_such.json' err.txt"
                 sh $<TARGET_FILE:tb_scoreboard>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(rtl.dpi_scoreboard.bad_scene PROPERTIES LABELS rtl)

# --- The RTL stages (docs/rtl.md) ---------------------------------------------------------------
# rtl_roms writes each stage's ROMs from the model's tables (the C API), at build time.
add_executable(rtl_roms tools/rtl_roms.cpp)
target_link_libraries(rtl_roms PRIVATE texsim_c texsim_testbench)
target_include_directories(rtl_roms PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The planar regression scenes: every plane lookup of each goes through the RTL. None of them
# saturates u or v, so rtl/scenes/plane_horizon.json (plane_checker with a texture 80 times
# denser) adds the pixels below the horizon where u, v leave s16.8.
set(RTL_COSIM_SCENES plane_checker plane_mips plane_contour plane_bc1 plane_chain two_ellipsoids)
set(rtl_scene_paths "")
foreach(s ${RTL_COSIM_SCENES})
  list(APPEND rtl_scene_paths ${PROJECT_SOURCE_DIR}/scenes/regress/${s}.json)
endforeach()
list(APPEND rtl_scene_paths ${PROJECT_SOURCE_DIR}/rtl/scenes/plane_horizon.json
     ${PROJECT_SOURCE_DIR}/rtl/scenes/lod_bindings.json)

# The co-simulation harness every stage shares (handshakes, timing model, comparisons, traces,
# waveforms); each stage's tb/STAGE_cosim.cpp gives its ports and its model calls.
add_library(rtl_cosim_harness STATIC tb/cosim_harness.cpp tb/stage_ports.cpp)
target_link_libraries(rtl_cosim_harness PUBLIC texsim_c texsim_timing)
target_include_directories(rtl_cosim_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Each design's SystemVerilog (its top is texsim_STAGE): a stage alone, or stages chained.
set(rtl_sources_perspective common/texsim_pipe_control.sv perspective/texsim_perspective.sv)
set(rtl_sources_lod common/texsim_pipe_control.sv lod/texsim_lod.sv)
set(rtl_sources_persp_lod common/texsim_pipe_control.sv common/texsim_fifo.sv
    perspective/texsim_perspective.sv lod/texsim_lod.sv chain/texsim_persp_lod.sv)
set(rtl_sources_trilinear common/texsim_pipe_control.sv trilinear/texsim_trilinear.sv)

# The builds verilated with --trace: their co-simulation's --vcd also writes the design's own
# signals (PREFIX.internal.vcd). One, to keep the build small; none in the sanitizer build:
# Verilator 5.006's trace runtime stores 64-bit values at 4-byte-aligned addresses
# (verilated_trace_imp.h, fullQData), undefined behaviour that UBSan stops on.
set(RTL_TRACED_BUILDS trilinear_default)
if(TEXSIM_SANITIZE)
  set(RTL_TRACED_BUILDS "")
endif()

# One build of an RTL stage and its co-simulation harness at one knob setting:
#   rtl_stage(STAGE NAME CONFIG PLANT KNOB=VALUE...)
# STAGE: perspective, lod, persp_lod or trilinear (rtl_sources_STAGE, top texsim_STAGE;
# tb/STAGE_cosim.cpp). KNOB=VALUE: the top's knob parameters (rtl/tools/rtl_parameters.hpp),
# also handed to the harness as RTL_PARAMETERS and each as RTL_KNOB. CONFIG: a
# configuration JSON whose knobs the parameters stand for ("-": the defaults); the harness
# refuses to run when a parameter differs from the model's knob. PLANT: −1, or the bit the
# planted data fault inverts (the build then also leaves its output register out, a planted
# handshake fault). Its ROM files (rtl_roms) and tests run in build/rtl/STAGE_NAME; the
# executable is STAGE_cosim_NAME.
function(rtl_stage stage name config plant)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${stage}_${name})
  file(MAKE_DIRECTORY ${dir})
  set(gargs "-GPLANT_BIT=${plant}")
  if(NOT plant EQUAL -1)
    list(APPEND gargs -GPLANT_NO_OUTPUT_REGISTER=1)
  endif()
  set(defs "")
  string(REPLACE ";" "," parameters "${ARGN}")
  list(APPEND defs "RTL_PARAMETERS=\"${parameters}\"")
  foreach(kv ${ARGN})
    string(REPLACE "=" ";" pair ${kv})
    list(GET pair 0 k)
    list(GET pair 1 v)
    list(APPEND gargs "-G${k}=${v}")
    list(APPEND defs "RTL_${k}=${v}")
  endforeach()
  set(config_arg -)
  set(config_dep "")
  if(NOT config STREQUAL "-")
    set(config_arg ${PROJECT_SOURCE_DIR}/${config})
    set(config_dep ${config_arg})
  endif()
  set(roms ${dir}/perspective_seeds.hex ${dir}/lod_log2.hex ${dir}/perspective.ys ${dir}/lod.ys
      ${dir}/persp_lod.ys ${dir}/trilinear.ys ${dir}/contour_gamma.hex ${dir}/contour.ys
      ${dir}/address.ys ${dir}/addr_filter.ys)
  add_custom_command(OUTPUT ${roms}
                     COMMAND rtl_roms ${PROJECT_SOURCE_DIR}/scenes/regress/plane_checker.json
                             ${config_arg} ${dir}
                     DEPENDS rtl_roms ${config_dep}
                     COMMENT "rtl_roms: the ROMs of ${stage}_${name}")
  add_custom_target(rtl_roms_${stage}_${name} DEPENDS ${roms})
  set(target ${stage}_cosim_${name})
  add_executable(${target} tb/${stage}_cosim.cpp)
  set(trace "")
  if("${stage}_${name}" IN_LIST RTL_TRACED_BUILDS)
    set(trace TRACE)
  endif()
  verilate(${target} ${trace} SOURCES ${rtl_sources_${stage}}
           TOP_MODULE texsim_${stage} PREFIX Vtexsim_${stage}
           DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/verilated_${stage}_${name}
           VERILATOR_ARGS -Wall ${gargs})
  target_compile_definitions(${target} PRIVATE ${defs})
  target_link_libraries(${target} PRIVATE rtl_cosim_harness)
  target_compile_options(${target} PRIVATE -Wno-error -Wno-unused-parameter
                         -Wno-unused-but-set-variable)
  add_dependencies(${target} rtl_roms_${stage}_${name})
  set(test_config "")
  if(NOT config STREQUAL "-")
    set(test_config --config ${config_arg})
  endif()
  set(${stage}_${name}_cosim_command $<TARGET_FILE:${target}> ${test_config} ${rtl_scene_paths}
      PARENT_SCOPE)
  set(${stage}_${name}_cosim_dir ${dir} PARENT_SCOPE)
endfunction()

# The tests of a stage's co-simulation, on the builds rtl_stage() made (docs/rtl.md):
#   rtl_cosim_tests(STAGE CONFIGS NAME... FIELD F [TRACED TRACE_STAGE TRACE_FIELD]
#                   [SCENES EXTRA_SCENE...] [EQUAL_SCENE SCENE] [BINDING B]
#                   [FAULT_SCENE SCENE] [TRACED_PIXELS FIRST:LAST])
# - rtl.cosim.STAGE.NAME for each build NAME: every pixel of the stage's scenes (and the EXTRA
#   ones) through the RTL, 0 mismatching fields and 0 cycle differences;
# - planted_fault_caught: the `planted` build's bit is caught and named as the field F, its
#   missing output register as a pixel handed on in another cycle than the timing model's
#   (under backpressure only, never free-running);
# - planted_fault_traced (with TRACED): through the traces and waveforms, texsim diff names the
#   pixel, TRACE_STAGE and TRACE_FIELD, and the RTL's handshake waveform differs from the
#   timing model's (in the pass's first cycles, or those of pixels FIRST … LAST);
# - traces_and_waves_equal: without the faults the two traces of SCENE (plane_contour unless
#   given) are equal, and so are the two waveforms, byte for byte.
# BINDING: the lookup the faults are named in (0, the texture, unless given); FAULT_SCENE: the
# scene of planted_fault_traced (plane_checker unless given).
function(rtl_cosim_tests stage)
  cmake_parse_arguments(T "" "FIELD;EQUAL_SCENE;BINDING;FAULT_SCENE;TRACED_PIXELS"
                        "CONFIGS;TRACED;SCENES" ${ARGN})
  set(traced_window "")
  if(T_TRACED_PIXELS)
    set(traced_window "--vcd-pixels ${T_TRACED_PIXELS}")
  endif()
  if(NOT T_EQUAL_SCENE)
    set(T_EQUAL_SCENE ${PROJECT_SOURCE_DIR}/scenes/regress/plane_contour.json)
  endif()
  if(NOT T_BINDING)
    set(T_BINDING 0)
  endif()
  if(NOT T_FAULT_SCENE)
    set(T_FAULT_SCENE ${PROJECT_SOURCE_DIR}/scenes/regress/plane_checker.json)
  endif()
  set(t rtl.cosim.${stage})
  foreach(name ${T_CONFIGS})
    add_test(NAME ${t}.${name} COMMAND ${${stage}_${name}_cosim_command} ${T_SCENES}
             WORKING_DIRECTORY ${${stage}_${name}_cosim_dir})
    set_tests_properties(${t}.${name} PROPERTIES LABELS rtl
                         PASS_REGULAR_EXPRESSION "pixel passes, 0 mismatching fields, 0 cycle differences")
  endforeach()
  add_test(NAME ${t}.planted_fault_caught
           COMMAND sh -c "! \"$@\" > out.txt 2>&1; cat out.txt; grep -q 'MISMATCH object [0-9]* binding ${T_BINDING} pixel ([0-9]*, [0-9]*) field ${T_FIELD}: rtl' out.txt && grep -q 'CYCLES object [0-9]* binding ${T_BINDING} (random backpressure) pixel ([0-9]*, [0-9]*) .* in cycle [0-9]* by the RTL' out.txt && ! grep -q 'CYCLES.*free-running' out.txt"
                   sh ${${stage}_planted_cosim_command}
           WORKING_DIRECTORY ${${stage}_planted_cosim_dir})
  set_tests_properties(${t}.planted_fault_caught PROPERTIES LABELS rtl)
  if(T_TRACED)
    list(GET T_TRACED 0 trace_stage)
    list(GET T_TRACED 1 trace_field)
    add_test(NAME ${t}.planted_fault_traced
             COMMAND sh -c "\"$1\" --trace planted --vcd planted ${traced_window} ${T_FAULT_SCENE} > /dev/null; \"$2\" diff planted.rtl.trace planted.model.trace > diff.txt; rc=$?; cat diff.txt; [ $rc -eq 1 ] && grep -q '^pixel ([0-9]*, [0-9]*) stage ${trace_stage} field ${trace_field}: A=' diff.txt && ! cmp planted.rtl.vcd planted.model.vcd"
                     sh $<TARGET_FILE:${stage}_cosim_planted> $<TARGET_FILE:texsim>
             WORKING_DIRECTORY ${${stage}_planted_cosim_dir})
    set_tests_properties(${t}.planted_fault_traced PROPERTIES LABELS rtl)
  endif()
  add_test(NAME ${t}.traces_and_waves_equal
           COMMAND sh -c "\"$1\" --trace default --vcd default \"$3\" > /dev/null && \"$2\" diff default.rtl.trace default.model.trace > diff.txt; rc=$?; cat diff.txt; [ $rc -eq 0 ] && grep -q '^traces equal' diff.txt && cmp default.rtl.vcd default.model.vcd"
                   sh $<TARGET_FILE:${stage}_cosim_default> $<TARGET_FILE:texsim> ${T_EQUAL_SCENE}
           WORKING_DIRECTORY ${${stage}_default_cosim_dir})
  set_tests_properties(${t}.traces_and_waves_equal PROPERTIES LABELS rtl)
endfunction()

# The default knobs (include/texsim/config.hpp), another setting of every perspective knob, and
# the defaults with one planted bit.
set(RTL_DEFAULT_KNOBS COEF_BITS=32 SEED_INDEX_BITS=7 SEED_BITS=10 NEWTON_STEPS=2
                      RECIP_FRAC_BITS=32 UV_FRAC_BITS=8 MUL_LATENCY=3)
rtl_stage(perspective default - -1 ${RTL_DEFAULT_KNOBS})
rtl_stage(perspective alt rtl/configs/alt.json -1 COEF_BITS=40 SEED_INDEX_BITS=5 SEED_BITS=12
          NEWTON_STEPS=3 RECIP_FRAC_BITS=36 UV_FRAC_BITS=6 MUL_LATENCY=2)
rtl_stage(perspective planted - 9 ${RTL_DEFAULT_KNOBS})

# The planted faults: bit 9 of N_u inverted, named as the field perspective.u.
rtl_cosim_tests(perspective CONFIGS default alt FIELD perspective.u
                TRACED persp.o0.texture u)

# --- The LOD stage ------------------------------------------------------------------------------
# The default knobs; another setting of every LOD knob (a 9-entry table, 16 log2 fraction bits,
# 5 λ fraction bits, the paper's footprint, the exact-D term, a 2-cycle multiply); the table
# without interpolation (latency 3: no multiplier), 1024 entries, 7 fraction bits, exact-D,
# FIFOs of three entries; the defaults with a planted bit (bit 6 of W's ROM entry).
set(RTL_LOD_DEFAULT_KNOBS LOG2_TABLE_BITS=6 LOG2_INTERPOLATE=1 LOG2_FRAC_BITS=12
                          LAMBDA_FRAC_BITS=8 EXACT_DISTANCE=0 MUL_LATENCY=3)
rtl_stage(lod default - -1 ${RTL_LOD_DEFAULT_KNOBS})
rtl_stage(lod alt rtl/configs/lod_alt.json -1 LOG2_TABLE_BITS=3 LOG2_INTERPOLATE=1
          LOG2_FRAC_BITS=16 LAMBDA_FRAC_BITS=5 EXACT_DISTANCE=1 MUL_LATENCY=2)
rtl_stage(lod step rtl/configs/lod_step.json -1 LOG2_TABLE_BITS=10 LOG2_INTERPOLATE=0
          LOG2_FRAC_BITS=7 LAMBDA_FRAC_BITS=8 EXACT_DISTANCE=1 MUL_LATENCY=4)
rtl_stage(lod planted - 6 ${RTL_LOD_DEFAULT_KNOBS})

# The planted faults: bit 6 of W's log2 table entry inverted, named as the field lod.lambda.
rtl_cosim_tests(lod CONFIGS default alt step FIELD lod.lambda TRACED lod.o0.texture lambda)

# --- The perspective and LOD stages chained through a FIFO ------------------------------------
# The default knobs (FIFO_DEPTH = timing.fifo_depth 4); every knob of both stages changed with
# FIFOs of one entry (a pixel every two cycles: the FIFO's registered flags against the timing
# model's); the defaults with the LOD's planted bit and missing output register inside the pair.
set(RTL_LOD_STAGE_KNOBS LOG2_TABLE_BITS=6 LOG2_INTERPOLATE=1 LOG2_FRAC_BITS=12
                        LAMBDA_FRAC_BITS=8 EXACT_DISTANCE=0)
rtl_stage(persp_lod default - -1 ${RTL_DEFAULT_KNOBS} ${RTL_LOD_STAGE_KNOBS} FIFO_DEPTH=4)
rtl_stage(persp_lod alt rtl/configs/chain_alt.json -1 COEF_BITS=40 SEED_INDEX_BITS=5
          SEED_BITS=12 NEWTON_STEPS=3 RECIP_FRAC_BITS=36 UV_FRAC_BITS=6 MUL_LATENCY=2
          LOG2_TABLE_BITS=3 LOG2_INTERPOLATE=1 LOG2_FRAC_BITS=16 LAMBDA_FRAC_BITS=5
          EXACT_DISTANCE=1 FIFO_DEPTH=1)
rtl_stage(persp_lod planted - 6 ${RTL_DEFAULT_KNOBS} ${RTL_LOD_STAGE_KNOBS} FIFO_DEPTH=4)

# A fault inside the pair is caught at its output and named: the LOD's planted bit as field
# lod.lambda, its missing output register as the pixel that leaves the pair in another cycle.
rtl_cosim_tests(persp_lod CONFIGS default alt FIELD lod.lambda)

# --- The trilinear filter stage -----------------------------------------------------------------
# The default knobs (4 guard bits, 8-bit weights, one bilinear unit: a two-level pixel makes two
# passes, II 2, latency 5; one level, latency 4); another setting of every knob it has (no guard
# bits, 4 subtexel bits, 5 γ bits, a 2-cycle pass on two units: every pixel II 1, latency 2, the
# γ lerp in the last cycle); the defaults with a planted bit (bit 8 of channel R's bottom row
# lerp). Two knob settings only, to keep CI's build small.
set(RTL_TRILINEAR_DEFAULT_KNOBS GUARD_BITS=4 SUBTEXEL_BITS=8 GAMMA_BITS=8 FILTER_LATENCY=4
                                BILINEAR_UNITS=1)
rtl_stage(trilinear default - -1 ${RTL_TRILINEAR_DEFAULT_KNOBS})
rtl_stage(trilinear alt rtl/configs/trilinear_alt.json -1 GUARD_BITS=0 SUBTEXEL_BITS=4
          GAMMA_BITS=5 FILTER_LATENCY=2 BILINEAR_UNITS=2)
rtl_stage(trilinear planted - 8 ${RTL_TRILINEAR_DEFAULT_KNOBS})

# The planted faults: bit 8 of R's bottom row lerp inverted, named as the field tri.r.
rtl_cosim_tests(trilinear CONFIGS default alt FIELD tri.r TRACED tri.o0.texture r)
# A window of pixels (1000 … 1010 of plane_checker: from pixel (40, 15)'s acceptance): the two
# handshake waveforms equal byte for byte and beginning with that pixel at the filter's input
# (x 40, y 15 in the first $dumpvars), and GTKWave's vcd2fst reads them; where the build traces
# the design's own signals, those too from the same cycle's falling edge on (else no such file).
set(internal_checks "[ ! -e window.internal.vcd ]")
if("trilinear_default" IN_LIST RTL_TRACED_BUILDS)
  set(internal_checks "grep -q 'scope module texsim_trilinear' window.internal.vcd && grep -q 'timescale 1ns' window.internal.vcd && [ $(grep -m1 '^#' window.internal.vcd | tr -d '#') -eq $(( $(grep -m1 '^#' window.rtl.vcd | tr -d '#') + 1 )) ] && vcd2fst window.internal.vcd window.internal.fst > /dev/null")
endif()
add_test(NAME rtl.cosim.trilinear.pixel_window_waves
         COMMAND sh -c "rm -f window.*; \"$1\" --vcd window --vcd-pixels 1000:1010 ${PROJECT_SOURCE_DIR}/scenes/regress/plane_checker.json > /dev/null && cmp window.rtl.vcd window.model.vcd && sed -n '/^.dumpvars/,/^.end/p' window.rtl.vcd > first.txt && grep -qxF 'b101000 $' first.txt && grep -qxF 'b1111 %' first.txt && grep -q 'filter_level' window.rtl.vcd && vcd2fst window.rtl.vcd window.rtl.fst > /dev/null && vcd2fst window.model.vcd window.model.fst > /dev/null && ${internal_checks}"
                 sh $<TARGET_FILE:trilinear_cosim_default>
         WORKING_DIRECTORY ${trilinear_default_cosim_dir})
set_tests_properties(rtl.cosim.trilinear.pixel_window_waves PROPERTIES LABELS rtl)

# --- The address stage ----------------------------------------------------------------------------
# The default knobs (subtexel_bits 8, the mip_pair layout, latency 2); another setting of every
# address knob (5 subtexel bits, the tiled layout, latency 4, FIFOs of two); the defaults with a
# planted bit (bit 3 of the fine level's wrapped i0). Besides the scenes of the other stages,
# rtl/scenes/address_wraps.json: non-power-of-two textures, every wrap mode, the nearest and
# bilinear filters; rtl/scenes/address_blocks.json: block-compressed textures (BC1 and BC3, from
# tests/make_dds) of odd sizes down to 2 × 1 texels, every block-grid offset's wrap of the first
# texels (i − du_L below 0 on levels narrower than du_L + 1 texels).
set(rtl_sources_address common/texsim_pipe_control.sv address/texsim_address.sv)
set(RTL_ADDRESS_DEFAULT_KNOBS SUBTEXEL_BITS=8 LAYOUT=2 ADDRESS_LATENCY=2)
rtl_stage(address default - -1 ${RTL_ADDRESS_DEFAULT_KNOBS})
rtl_stage(address alt rtl/configs/address_alt.json -1 SUBTEXEL_BITS=5 LAYOUT=1 ADDRESS_LATENCY=4)
rtl_stage(address planted - 3 ${RTL_ADDRESS_DEFAULT_KNOBS})
set(rtl_address_wraps ${PROJECT_SOURCE_DIR}/rtl/scenes/address_wraps.json
    ${PROJECT_SOURCE_DIR}/rtl/scenes/address_blocks.json)

# The row_major layout at a third setting (subtexel_bits 7, latency 3): a third verilated
# configuration, which CI leaves out (its time budget); -DTEXSIM_RTL_EXTRA_CONFIGS=ON adds it.
option(TEXSIM_RTL_EXTRA_CONFIGS "RTL co-simulations at further knob settings (not in CI)" OFF)
set(address_configs default alt)
if(TEXSIM_RTL_EXTRA_CONFIGS)
  rtl_stage(address row_major rtl/configs/address_row_major.json -1 SUBTEXEL_BITS=7 LAYOUT=0
            ADDRESS_LATENCY=3)
  list(APPEND address_configs row_major)
endif()
# The planted faults: bit 3 of the fine level's wrapped i0 inverted, named as the field
# address.fi0.
rtl_cosim_tests(address CONFIGS ${address_configs} FIELD address.fi0 TRACED addr.o0.texture fi0
                SCENES ${rtl_address_wraps} EQUAL_SCENE
                ${PROJECT_SOURCE_DIR}/rtl/scenes/address_wraps.json)

# --- The contour stage ----------------------------------------------------------------------------
# The default knobs (12 fraction bits, 4 guard bits, γ' = frac(−λ), mul_latency 3: latency 4);
# another setting of every knob it has (rtl/configs/contour_alt.json: 9 fraction bits, fewer
# than t's 8 + 2 guard bits so d is rounded; the linear γ' ROM; mul_latency 1: latency 2, the
# multiply in the last cycle; contour.rule footprint; FIFOs of two); the defaults with a planted
# bit (bit 10 of D). Its pixels are the contour planes' shape lookups: plane_contour and
# rtl/scenes/contour_planes.json (λ ≥ 0 and < 0 down to −16, textured and constant layers).
set(rtl_sources_contour common/texsim_pipe_control.sv contour/texsim_contour.sv)
set(RTL_CONTOUR_DEFAULT_KNOBS FRAC_BITS=12 GUARD_BITS=4 GAMMA_READING=0 MUL_LATENCY=3)
rtl_stage(contour default - -1 ${RTL_CONTOUR_DEFAULT_KNOBS})
rtl_stage(contour alt rtl/configs/contour_alt.json -1 FRAC_BITS=9 GUARD_BITS=2 GAMMA_READING=1
          MUL_LATENCY=1)
rtl_stage(contour planted - 10 ${RTL_CONTOUR_DEFAULT_KNOBS})
# With -DTEXSIM_RTL_EXTRA_CONFIGS=ON (not in CI) a third setting: 16 fraction bits (no rounding
# of d or of a λ ≥ 0 T), 8 guard bits, 5 λ fraction bits, mul_latency 5, FIFOs of one entry.
set(contour_configs default alt)
if(TEXSIM_RTL_EXTRA_CONFIGS)
  rtl_stage(contour wide rtl/configs/contour_wide.json -1 FRAC_BITS=16 GUARD_BITS=8
            GAMMA_READING=0 MUL_LATENCY=5)
  list(APPEND contour_configs wide)
endif()
set(rtl_contour_planes ${PROJECT_SOURCE_DIR}/rtl/scenes/contour_planes.json)
# The planted faults: bit 10 of D inverted, named as the field contour.delta of the shape lookup.
rtl_cosim_tests(contour CONFIGS ${contour_configs} FIELD contour.delta BINDING 1
                TRACED contour.o0.shape delta SCENES ${rtl_contour_planes}
                EQUAL_SCENE ${rtl_contour_planes}
                FAULT_SCENE ${PROJECT_SOURCE_DIR}/scenes/regress/plane_contour.json)

# --- The address stage → texel memory port → trilinear stage ----------------------------------
# The chain of the timing model's address, tag, fragment FIFO, read and filter stages, its memory
# port served by the harness from the model's texture image at the timing model's latency per
# lookup (its tag check, texel cache and memory; docs/rtl.md). The default knobs; another
# setting (rtl/configs/addr_filter_alt.json: the address and trilinear alt knobs, FIFOs of two,
# a fragment FIFO of 8, 32-byte lines, one cache port, a 2 KiB 2-way cache, memory latency 40,
# 3 outstanding misses); the defaults with a planted fault in the memory path (bit 0 of the
# fine texel 0's word address at the request port: its neighbour's word, in the same line) and
# the trilinear stage's output register left out. Its scenes are the other stages' less the
# block-compressed ones (plane_bc1, address_blocks.json): its read stage takes texel words and
# has no block decoder, and the co-simulation refuses such a lookup.
set(rtl_scene_paths_all ${rtl_scene_paths})
list(REMOVE_ITEM rtl_scene_paths ${PROJECT_SOURCE_DIR}/scenes/regress/plane_bc1.json)
set(rtl_addr_filter_extra ${PROJECT_SOURCE_DIR}/rtl/scenes/address_wraps.json)
set(rtl_sources_addr_filter common/texsim_pipe_control.sv common/texsim_fifo.sv
    address/texsim_address.sv trilinear/texsim_trilinear.sv chain/texsim_addr_filter.sv)
set(RTL_ADDR_FILTER_DEFAULT_KNOBS ${RTL_ADDRESS_DEFAULT_KNOBS} GUARD_BITS=4 GAMMA_BITS=8
    FILTER_LATENCY=4 BILINEAR_UNITS=1 FIFO_DEPTH=4 FRAGMENT_FIFO=256 LINE_BYTES=64 CACHE_PORTS=4)
rtl_stage(addr_filter default - -1 ${RTL_ADDR_FILTER_DEFAULT_KNOBS})
rtl_stage(addr_filter alt rtl/configs/addr_filter_alt.json -1 SUBTEXEL_BITS=5 LAYOUT=1
          ADDRESS_LATENCY=4 GUARD_BITS=0 GAMMA_BITS=5 FILTER_LATENCY=2 BILINEAR_UNITS=2
          FIFO_DEPTH=2 FRAGMENT_FIFO=8 LINE_BYTES=32 CACHE_PORTS=1)
rtl_stage(addr_filter planted - 0 ${RTL_ADDR_FILTER_DEFAULT_KNOBS})
set(rtl_scene_paths ${rtl_scene_paths_all})
# The planted fault: named as the field addr_filter.f_word0 (and the colours it changes); the
# missing output register shows in the waveforms of plane_checker's row 28 (pixels 1792 …),
# where two-level pixels back the filter up.
rtl_cosim_tests(addr_filter CONFIGS default alt FIELD addr_filter.f_word0
                TRACED addr_filter.o0.texture f_word0 SCENES ${rtl_addr_filter_extra}
                TRACED_PIXELS 1792:1830)
# The port served by a memory of a fixed latency instead (addr_filter_cosim --memory-latency N,
# not the timing model's code): at latency 1 with a cache that holds every texture's image
# (rtl/configs/addr_filter_fixed.json: 1 MiB) it is the timing model's warm cache, compared cycle
# for cycle; at 25 cycles, a memory the timing model lacks, the values alone.
add_test(NAME rtl.cosim.addr_filter.fixed_latency
         COMMAND ${addr_filter_default_cosim_command} ${rtl_addr_filter_extra} --memory-latency 1
                 --config ${PROJECT_SOURCE_DIR}/rtl/configs/addr_filter_fixed.json
         WORKING_DIRECTORY ${addr_filter_default_cosim_dir})
set_tests_properties(rtl.cosim.addr_filter.fixed_latency PROPERTIES LABELS rtl
                     PASS_REGULAR_EXPRESSION "pixel passes, 0 mismatching fields, 0 cycle differences")
add_test(NAME rtl.cosim.addr_filter.fixed_latency_values
         COMMAND $<TARGET_FILE:addr_filter_cosim_default> --memory-latency 25
                 ${PROJECT_SOURCE_DIR}/scenes/regress/plane_checker.json ${rtl_addr_filter_extra}
         WORKING_DIRECTORY ${addr_filter_default_cosim_dir})
set_tests_properties(rtl.cosim.addr_filter.fixed_latency_values PROPERTIES LABELS rtl
                     PASS_REGULAR_EXPRESSION "[1-9][0-9]* pixel passes, 0 mismatching fields, cycles not compared")
