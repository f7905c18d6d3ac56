cmake_minimum_required(VERSION 3.25)
project(texsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TEXSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TEXSIM_TESTS "Build the test suite" ON)
option(TEXSIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(TEXSIM_RTL "Build the RTL co-simulation under Verilator (rtl/; needs TEXSIM_TESTS)" ON)

# No FMA contraction: per-primitive setup in floating point must give the same bits with any
# compiler (GCC contracts by default outside ISO mode, clang within expressions).
add_compile_options(-Wall -Wextra -Werror -ffp-contract=off)
# GCC 12 at -O3 warns falsely about std::string concatenation inside libstdc++ (-Wrestrict,
# GCC bug 105329, fixed in GCC 13); the warning says nothing about this code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(TEXSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)

add_subdirectory(src)
add_subdirectory(sim)
include(cmake/Install.cmake)
if(TEXSIM_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(TEXSIM_RTL)
    add_subdirectory(rtl) # the SystemVerilog scoreboard under Verilator (its CTest tests: label rtl)
  endif()
endif()
if(TEXSIM_FUZZ)
  add_subdirectory(fuzz)
endif()
