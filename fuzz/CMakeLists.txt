# libFuzzer targets (docs/building.md, "Fuzzing"): the scene/configuration loader and the trace
# reader. Built with -DTEXSIM_FUZZ=ON and clang only. The fuzzers link their own copy of the model
# library, compiled with coverage instrumentation and ASan + UBSan, so that no other target of
# the build changes.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TEXSIM_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()

set(TEXSIM_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)

get_target_property(TEXSIM_FUZZ_MODEL_SOURCES texsim_model SOURCES)
add_library(texsim_model_fuzz STATIC ${TEXSIM_FUZZ_MODEL_SOURCES})
target_include_directories(texsim_model_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/include
                                              PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(texsim_model_fuzz PUBLIC TEXSIM_VERSION="${PROJECT_VERSION}")
target_compile_options(texsim_model_fuzz PRIVATE ${TEXSIM_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_link_libraries(texsim_model_fuzz PUBLIC nlohmann_json::nlohmann_json glm::glm texsim_highway
                                        zstd::libzstd_shared ${CMAKE_DL_LIBS})
# Scenes naming image files read them through the image I/O module (src/image_io).
add_dependencies(texsim_model_fuzz texsim_oiio)

foreach(name fuzz_scene fuzz_trace)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${TEXSIM_FUZZ_FLAGS} -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE texsim_model_fuzz)
endforeach()
