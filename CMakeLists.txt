cmake_minimum_required(VERSION 3.25)
project(samp VERSION 0.2.0 DESCRIPTION "Scene-aware motion synthesis service" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the client is a shared library
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SAMP_BUILD_TESTS "Build the tests" ON)
option(SAMP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SAMP_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(SAMP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# Portable by default. x86-64-v4 (AVX-512) is much faster on our Zen 5 machines
# but does not run everywhere; plain -march=native mis-tunes with g++ 12.
set(SAMP_ARCH "x86-64-v2" CACHE STRING "Value for -march (x86-64-v2, x86-64-v3, x86-64-v4)")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -march=${SAMP_ARCH})
if(SAMP_ARCH STREQUAL "x86-64-v4")
  # g++ 12 warns about Eigen's own AVX-512 code (maybe-uninitialized lanes
  # that are never read); the warning is noise there and hides real ones.
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(SAMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SampDependencies)

add_subdirectory(core)
add_subdirectory(studio)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(tools)
# The trainers need libtorch (optional, cmake/SampDependencies.cmake).
if(Torch_FOUND)
  add_subdirectory(training)
endif()

if(SAMP_BUILD_TESTS OR SAMP_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SAMP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
