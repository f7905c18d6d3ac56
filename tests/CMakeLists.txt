# One doctest executable per tests/test_*.cpp; CTest runs each test case on its own.
include(${doctest_DIR}/doctest.cmake)

add_library(texsim_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(texsim_doctest_main PUBLIC doctest::doctest)

# Each test file by name with its CTest label (docs/building.md "Labels and the quick subset"):
#   unit  one stage, unit or library in-process, on hand-made inputs
#   e2e   whole scenes through the testbench or the real `texsim` process
# Either may add `slow` (over a minute on a 2-core machine, Release). `ctest -L unit` is the
# quick subset, `ctest -LE slow` everything but the slow ones.
set(TEXSIM_UNIT_TESTS
  test_address test_mip_pair test_blockcodec test_contour test_contour_lanes test_fast_sampler test_fixed_exhaustive
  test_fixed_random test_geometry test_lod test_oiio_crosscheck test_perspective
  test_properties test_shading test_texture test_timing test_trace test_trilinear
  test_volume_mapping test_volume_texture)
set(TEXSIM_E2E_TESTS
  test_bad_input test_bad_input_limits test_bench test_chain test_composed test_contour_render
  test_freeform test_freeform_scene test_hard_cases test_image_io test_outputs test_render test_scene
  test_signals test_regress test_sweep test_threads test_timing_frame test_trace_zstd test_verifier
  test_volume_file test_volume_scene)
set(TEXSIM_SLOW_TESTS test_bad_input_limits test_outputs)

function(texsim_add_doctest name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE texsim_doctest_main texsim_sim doctest::doctest
                                        OpenImageIO::OpenImageIO)
  target_compile_definitions(${name} PRIVATE
    TEXSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TEXSIM_BINARY="$<TARGET_FILE:texsim>")
  add_dependencies(${name} texsim)
  set(labels ${label})
  if(name IN_LIST TEXSIM_SLOW_TESTS)
    list(APPEND labels slow)
  endif()
  doctest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TEST_LIST ${name}_cases)
  # Debian's doctest.cmake (2.4.9) appends a LABELS of its own after PROPERTIES, so the labels
  # are set by a script CTest includes after the discovered tests.
  set(labels_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_script}"
       "if(DEFINED ${name}_cases)\n"
       "  set_tests_properties(\${${name}_cases} PROPERTIES LABELS \"${labels}\")\n"
       "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_script}")
endfunction()
# The quick subset's binaries alone: `cmake --build build --target unit_tests`.
add_custom_target(unit_tests)
foreach(name ${TEXSIM_UNIT_TESTS})
  texsim_add_doctest(${name} unit)
  add_dependencies(unit_tests ${name})
endforeach()
foreach(name ${TEXSIM_E2E_TESTS})
  texsim_add_doctest(${name} e2e)
endforeach()
# libsquish (Debian's libsquish-dev, a static library): the BC1/BC3 reference decoder the block
# decoder is checked against, and the compressor of the DDS files the tests write
# (tests/dds_writer.hpp); make_dds writes the scenes' DDS textures (docs/scenes.md).
find_path(TEXSIM_SQUISH_INCLUDE squish.h REQUIRED)
find_library(TEXSIM_SQUISH_LIBRARY squish REQUIRED)
add_library(texsim_squish INTERFACE)
target_include_directories(texsim_squish INTERFACE ${TEXSIM_SQUISH_INCLUDE})
target_link_libraries(texsim_squish INTERFACE ${TEXSIM_SQUISH_LIBRARY})
target_link_libraries(test_blockcodec PRIVATE texsim_squish)
target_include_directories(test_blockcodec PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_executable(make_dds make_dds.cpp)
target_link_libraries(make_dds PRIVATE texsim_model texsim_squish)
# The committed scene texture is what make_dds writes today (its bytes, not just its pixels).
add_test(NAME make_dds.scene_texture
  COMMAND sh -c "\"$1\" bc1 64 64 \"$2\" && cmp \"$2\" scenes/plane_bc1.dds"
          sh $<TARGET_FILE:make_dds> ${CMAKE_CURRENT_BINARY_DIR}/plane_bc1.dds
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(make_dds.scene_texture PROPERTIES LABELS unit)
# The image I/O module's loader, in-process and by path (src/image_io/image_io.hpp).
target_include_directories(test_image_io PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(test_image_io PRIVATE TEXSIM_IMAGE_IO_MODULE="$<TARGET_FILE:texsim_oiio>")

# Regression: each scene of scenes/regress/ traced (with the timing model: its per-pixel issue
# and retire cycles are in the trace, so a timing change is caught) and diffed against its
# golden trace (scripts/regress.sh --refresh rewrites them on purpose; docs/regression.md).
# A scene's .zst trace is at most 10 % of its plain trace on these; on the others zstd of the
# text does not reach it at any level (docs/trace_format.md "Compressed traces" has the table).
set(TEXSIM_ZST_BOUNDED_SCENES plane_checker plane_contour plane_mips two_ellipsoids)
file(GLOB TEXSIM_REGRESS_SCENES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/regress/*.json)
foreach(scene ${TEXSIM_REGRESS_SCENES})
  get_filename_component(name ${scene} NAME_WE)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/regress-${name}.trace")
  add_test(NAME regression.${name}
    COMMAND sh -c "\"$1\" trace scenes/regress/${name}.json -o \"${out}\" --timing --check --quiet && \"$1\" diff tests/golden/${name}.trace \"${out}\""
            sh $<TARGET_FILE:texsim>
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(regression.${name} PROPERTIES LABELS e2e)
  # The same on the portable SIMD target, which every CPU runs (and the sanitizer build checks
  # in plain C++): the bits do not depend on the target.
  set(out_portable "${CMAKE_CURRENT_BINARY_DIR}/regress-${name}.emu128.trace")
  add_test(NAME regression.${name}.emu128
    COMMAND sh -c "\"$1\" --simd EMU128 trace scenes/regress/${name}.json -o \"${out_portable}\" --timing --check --quiet && \"$1\" diff tests/golden/${name}.trace \"${out_portable}\""
            sh $<TARGET_FILE:texsim>
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(regression.${name}.emu128 PROPERTIES LABELS e2e)
  # The same trace as .zst: the zstd CLI gives back the plain bytes, `texsim diff` reads both;
  # the size bound of docs/trace_format.md where zstd meets it (the scenes listed above).
  set(max_percent "")
  if(name IN_LIST TEXSIM_ZST_BOUNDED_SCENES)
    set(max_percent 10)
  endif()
  add_test(NAME trace_zst.${name}
    COMMAND tests/trace_zst.sh $<TARGET_FILE:texsim> ${name} ${CMAKE_CURRENT_BINARY_DIR}
            ${max_percent}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(trace_zst.${name} PROPERTIES LABELS e2e)
endforeach()

# The C API from plain C (include/texsim/texsim.h): linked by the C++ linker, for the model.
add_executable(test_capi test_capi.c)
target_link_libraries(test_capi PRIVATE texsim_c m)
set_target_properties(test_capi PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                                           LINKER_LANGUAGE CXX)
add_test(NAME capi.stages_from_c COMMAND test_capi ${PROJECT_SOURCE_DIR})
set_tests_properties(capi.stages_from_c PROPERTIES LABELS unit)
add_dependencies(unit_tests test_capi)

# Packaging: `cmake --install` into a temporary prefix, and a consumer project built against it
# with CMake and with pkg-config (tests/consumer). A sanitizer build's libraries need the
# consumer built with the same sanitizers.
set(consumer_flags "")
if(TEXSIM_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install.consumer
  COMMAND tests/install_consumer.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test
          ${CMAKE_CXX_COMPILER} ${consumer_flags}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(install.consumer PROPERTIES LABELS e2e)

# `texsim regress` against a real single-node Slurm the test starts and stops itself (munge,
# slurmctld, slurmd; tests/slurm_regress.sh). Skipped (exit 77) unless root with Slurm
# installed; CI sets TEXSIM_REQUIRE_SLURM=1, which makes that a failure.
add_test(NAME slurm.regress
  COMMAND tests/slurm_regress.sh $<TARGET_FILE:texsim> ${CMAKE_CURRENT_BINARY_DIR}/slurm-test
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.regress PROPERTIES LABELS "slurm;slow" SKIP_RETURN_CODE 77
                                              TIMEOUT 900)

# Sharding (docs/regression.md "Sharding"): a 3840×2160 frame with --timing traced whole and as
# three row bands, the bands concatenated equal to the whole, by streaming hashes
# (tests/shard_trace.sh; 2 × 5.5 GB of text hashed, none stored): 44 s in Release. The
# sanitizer build runs the same check at 960×540 (1/16 of the text; the code path is the same,
# and the 4K frame is the Release and clang suites' job) to keep CI's ASan stage bounded.
set(shard_resolution 3840x2160)
if(TEXSIM_SANITIZE)
  set(shard_resolution 960x540)
endif()
add_test(NAME shard.trace_4k
  COMMAND tests/shard_trace.sh $<TARGET_FILE:texsim> scenes/regress/plane_checker.json
          ${shard_resolution} 3
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(shard.trace_4k PROPERTIES LABELS "e2e;slow" TIMEOUT 1200)
