# ClearFlow: headless remote visualization of large fluid-flow simulations.
cmake_minimum_required(VERSION 3.20)
project(ClearFlow VERSION 0.1.0 LANGUAGES CXX)

if(NOT DEFINED CMAKE_CXX_STANDARD)  # a plain set() would shadow -DCMAKE_CXX_STANDARD=...
  set(CMAKE_CXX_STANDARD 20)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CLEARFLOW_WERROR "Treat warnings as errors (on in CI)" OFF)
option(CLEARFLOW_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(CLEARFLOW_BUILD_BENCH "Build the benchmarks in bench/" ${PROJECT_IS_TOP_LEVEL})
# CLEARFLOW_FUZZ=ON: a build of the libFuzzer targets in tests/fuzz only (README "Fuzzing"):
# clang, every target instrumented for libFuzzer with ASan and UBSan; the rest of the project
# is built only as far as the fuzz targets need it.
option(CLEARFLOW_FUZZ "Build only the libFuzzer targets of tests/fuzz (needs clang)" OFF)

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Protobuf REQUIRED)  # module mode: Debian ships no protobuf-config.cmake
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Boost 1.74 REQUIRED CONFIG)
find_package(embree 3 CONFIG REQUIRED)  # Debian: libembree-dev (target "embree")
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

# Warnings come from one INTERFACE target so every ClearFlow target gets the same set.
add_library(clearflow_warnings INTERFACE)
target_compile_options(clearflow_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local> -Wno-missing-field-initializers)
if(CLEARFLOW_WERROR)
  target_compile_options(clearflow_warnings INTERFACE -Werror)
endif()
add_library(clearflow::warnings ALIAS clearflow_warnings)

# CLEARFLOW_SANITIZE=address,undefined (deploy/test.sh builds it into build-asan/): every target,
# tests included, is instrumented; any report halts the process, so a test with undefined
# behaviour or a bad access fails instead of printing and passing.
set(CLEARFLOW_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (e.g. address,undefined)")
if(CLEARFLOW_SANITIZE)
  # -g1 (line tables) is all a report's stack needs and keeps the instrumented build and its
  # links far lighter than full debug info; deploy/setup.sh builds it at -O1 for the same reason.
  add_compile_options(-fsanitize=${CLEARFLOW_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${CLEARFLOW_SANITIZE})
endif()

include(cmake/ClearFlowTest.cmake)

if(CLEARFLOW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CLEARFLOW_FUZZ=ON needs clang for libFuzzer, got ${CMAKE_CXX_COMPILER_ID} "
            "${CMAKE_CXX_COMPILER}: configure with -DCMAKE_CXX_COMPILER=clang++-14 (Debian "
            "packages clang-14 libclang-rt-14-dev llvm-14: deploy/setup.sh --fuzz-packages)")
  endif()
  if(CLEARFLOW_SANITIZE)
    message(FATAL_ERROR "CLEARFLOW_FUZZ=ON brings its own sanitizers; leave CLEARFLOW_SANITIZE empty")
  endif()
  # Coverage for libFuzzer in every ClearFlow object; the fuzz binaries add -fsanitize=fuzzer
  # (libFuzzer's main) at link time.
  # -O1 (after the build type's -O3, so it wins) and assertions on: libFuzzer's advice, and
  # the build takes half the time.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g -O1 -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(common EXCLUDE_FROM_ALL)
  add_subdirectory(proto EXCLUDE_FROM_ALL)
  add_subdirectory(server EXCLUDE_FROM_ALL)
  add_subdirectory(client EXCLUDE_FROM_ALL)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(common)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)
if(CLEARFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CLEARFLOW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
