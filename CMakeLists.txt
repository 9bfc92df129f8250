cmake_minimum_required(VERSION 3.25)
project(voussoir VERSION 0.1.0 LANGUAGES CXX)

# voussoir: masonry shell structures with discrete equivalence classes.
# Dependencies come from Debian packages only (see scripts/setup).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VOUSSOIR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VOUSSOIR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# libFuzzer targets (tests/fuzz, run by scripts/fuzz): needs clang; everything is then built
# with coverage instrumentation, ASan and UBSan (a UBSan report stops the run).
option(VOUSSOIR_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)

# Debian's Python, whose pytest-3 and numpy the tests use (not another python3 on PATH).
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# The certified double-double arithmetic in geometry/ relies on every floating-point
# operation being rounded as written: no contraction into fused multiply-adds.
add_compile_options(-Wall -Wextra -ffp-contract=off)
if(VOUSSOIR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VOUSSOIR_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
# SLEEF (Debian libsleef-dev) has no CMake package: its deterministic scalar functions back
# geometry/dmath.h.
find_path(SLEEF_INCLUDE_DIR sleef.h REQUIRED)
find_library(SLEEF_LIBRARY sleef REQUIRED)
# CLP (Debian coinor-libclp-dev) solves the equilibrium LPs of analysis/; no CMake package
# either. Its objects are built into libvoussoir.a (cmake/deterministic_clp.cmake).
find_path(CLP_INCLUDE_DIR ClpSimplex.hpp PATH_SUFFIXES coin REQUIRED)

add_subdirectory(lib/voussoir)
add_subdirectory(tools)


if(VOUSSOIR_BUILD_TESTS OR VOUSSOIR_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
if(VOUSSOIR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VOUSSOIR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(VOUSSOIR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The Python module, when pybind11 and the Python headers are there (scripts/setup installs
# pybind11-dev, python3-dev, python3-numpy and python3-pytest).
option(VOUSSOIR_BUILD_PYTHON "Build the voussoir Python module (needs pybind11)" ON)
if(VOUSSOIR_BUILD_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND AND Python3_Development_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 or the Python headers not found: no Python module")
  endif()
endif()
