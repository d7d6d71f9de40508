cmake_minimum_required(VERSION 3.25)
project(mirage VERSION 0.1.0 LANGUAGES C CXX)  # C: the DDS IDL compiler's generated types

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MIRAGE_WERROR "Treat compiler warnings as errors" OFF)
option(MIRAGE_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(MIRAGE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(MIRAGE_BUILD_FUZZERS "Build the fuzz harnesses and their seed generator (fuzz/)" ON)
# The physics simulator (core/sim/physics_robot: a MuJoCo Jackal; Debian's libmujoco-dev 2.2.2,
# its CMake package 'mujoco'). ON (default) requires it; the images, which do not simulate,
# build without it.
option(MIRAGE_WITH_PHYSICS "Build the MuJoCo physics simulator" ON)
# The CPU the binaries are built for. Eigen is header-only, so every translation unit must agree
# on the vector width: the flag applies project-wide. "native" (default) uses all of the build
# machine's instructions (AVX-512 on the project's machines: 3-4x faster training); pass
# x86-64-v3 (AVX2 + FMA) or an empty value for binaries that run on older CPUs.
set(MIRAGE_ARCH "native" CACHE STRING "Target CPU for -march (empty: compiler default)")
if(MIRAGE_ARCH)
  add_compile_options(-march=${MIRAGE_ARCH})
endif()

# Sanitizers for every target (the sanitize preset: address,undefined), and libFuzzer's
# coverage instrumentation with the fuzz harnesses linked against libFuzzer (clang only).
set(MIRAGE_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(MIRAGE_FUZZ "Instrument for libFuzzer and link the fuzz harnesses with it (clang)" OFF)
if(MIRAGE_SANITIZE)
  add_compile_options(-fsanitize=${MIRAGE_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MIRAGE_SANITIZE})
endif()
if(MIRAGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MIRAGE_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(MirageWarnings)

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)  # after Protobuf (Debian's gRPC config needs it found first)
find_package(spdlog CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
if(MIRAGE_WITH_PHYSICS)
  find_package(mujoco 2.2 CONFIG REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(logging)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(robot_bridge)

if(MIRAGE_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MIRAGE_BUILD_FUZZERS)
  add_subdirectory(fuzz)  # after enable_testing(): it registers the harnesses' corpus tests
endif()
if(MIRAGE_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
