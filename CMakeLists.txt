cmake_minimum_required(VERSION 3.25)
project(texsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TEXSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TEXSIM_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra -Werror)
if(TEXSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

include(cmake/Dependencies.cmake)

add_subdirectory(src)
add_subdirectory(sim)
if(TEXSIM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
