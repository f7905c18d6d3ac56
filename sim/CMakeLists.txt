# Testbench, timing model and command line (SPEC §5, §6), one library per layer, each
# depending only on the ones below it; a new source file is added here by name. Their headers
# are included as "testbench/…", "timing/…" from this folder, or from include/texsim/sim once
# installed (cmake/Install.cmake).
set(TEXSIM_SIM_INCLUDE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/texsim/sim>)
#
#   texsim_geometry   the free forms' surfaces and their ray intersection (Embree)
#   texsim_unit       the texture unit composed for a scene (Pipeline): the stages' units and
#                     their batches (FastSampler) for planes, the free-form and volume path,
#                     each lookup's goldens beside it
#   texsim_testbench  the walk over pixels, the accuracy statistics, the sinks (EXR, trace),
#                     the output rules
#   texsim_plot       SVG plots
#   texsim_timing     the cycle-accurate timing model over the testbench's lookups
#   texsim_verify     the conformance verifier: each pixel against the APIs' precision rules
#   texsim_tools      sweeps, the benchmark and the command line's subcommands
#   texsim            the executable (cli/main.cpp)

add_library(texsim_geometry STATIC
  geometry/geometry.cpp
  geometry/heightnet.cpp
  geometry/quadrics.cpp
  geometry/transform.cpp)
target_include_directories(texsim_geometry PUBLIC ${TEXSIM_SIM_INCLUDE})
target_link_libraries(texsim_geometry PUBLIC texsim_model PRIVATE embree)

add_library(texsim_unit STATIC
  unit/fast_sampler.cpp
  unit/pipeline.cpp
  unit/pipeline_shade.cpp
  unit/freeform.cpp
  unit/volume_path.cpp
  unit/shading.cpp
  unit/golden_lookup.cpp)
target_include_directories(texsim_unit PUBLIC ${TEXSIM_SIM_INCLUDE}
                                       # the stages' lane code (src/*/…-inl.h) that the batches
                                       # compose
                                       PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(texsim_unit PUBLIC texsim_model texsim_geometry)

add_library(texsim_testbench STATIC
  testbench/run_frame.cpp
  testbench/pending_file.cpp
  testbench/error_stats.cpp
  testbench/exr_sink.cpp
  testbench/trace_sink.cpp
  testbench/volume_trace.cpp)
target_include_directories(texsim_testbench PUBLIC ${TEXSIM_SIM_INCLUDE})
# The EXR is written through the image I/O module (src/image_io); no header of the testbench
# names it.
target_link_libraries(texsim_testbench PUBLIC texsim_unit)
target_include_directories(texsim_testbench PRIVATE ${PROJECT_SOURCE_DIR}/src)

add_library(texsim_plot STATIC plot/svg_plot.cpp)
target_include_directories(texsim_plot PUBLIC ${TEXSIM_SIM_INCLUDE})
target_link_libraries(texsim_plot PUBLIC texsim_model)

add_library(texsim_timing STATIC
  timing/pipe_stage.cpp
  timing/stage_timing.cpp
  timing/tag_check.cpp
  timing/texel_cache.cpp
  timing/texture_memory.cpp
  timing/timing_model.cpp
  timing/frame_timing.cpp
  timing/timing_stats.cpp
  timing/vcd_writer.cpp
  timing/timing_study.cpp)
target_link_libraries(texsim_timing PUBLIC texsim_testbench texsim_plot)

add_library(texsim_verify STATIC
  verify/rules.cpp
  verify/verifier.cpp
  verify/report.cpp)
target_link_libraries(texsim_verify PUBLIC texsim_testbench)

add_library(texsim_tools STATIC
  sweep/sweep_math.cpp
  sweep/sweep.cpp
  sweep/sweep_output.cpp
  sweep/pareto_csv.cpp
  regress/jobs.cpp
  regress/regress.cpp
  bench/oiio_lookups.cpp
  bench/bench.cpp
  cli/cli.cpp
  cli/cmd_bench.cpp
  cli/cmd_config.cpp
  cli/cmd_diff.cpp
  cli/cmd_info.cpp
  cli/cmd_pareto.cpp
  cli/cmd_regress.cpp
  cli/cmd_render.cpp
  cli/cmd_sweep.cpp
  cli/cmd_verify.cpp)
target_link_libraries(texsim_tools PUBLIC texsim_timing texsim_verify CLI11::CLI11)
# The manifest loader reads JSON as strictly as the scene loader (src/core/strict_json.hpp).
target_include_directories(texsim_tools PRIVATE ${PROJECT_SOURCE_DIR}/src)

# Everything above, for the tests.
add_library(texsim_sim INTERFACE)
target_link_libraries(texsim_sim INTERFACE texsim_tools)

add_executable(texsim cli/main.cpp)
target_link_libraries(texsim PRIVATE texsim_tools)

# The C API (include/texsim/texsim.h) over the texture unit, for C and DPI-C testbenches.
add_library(texsim_c STATIC capi/texsim_c.cpp)
target_link_libraries(texsim_c PUBLIC texsim_unit)
