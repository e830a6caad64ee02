cmake_minimum_required(VERSION 3.16)
project(Schlieren VERSION 0.1.0 LANGUAGES C CXX)

# Computational schlieren and shadowgraph imaging: a VTK-free core library,
# with tests and benchmarks. Filters (VTK) and Plugin (ParaView) build on it.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCHLIEREN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SCHLIEREN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# The trace kernel is built for the machine that builds it: binaries are
# meant to run where they are built. Switch off for portable packages.
option(SCHLIEREN_NATIVE "Compile with -march=native" ON)
option(SCHLIEREN_WARNINGS_AS_ERRORS "Treat warnings in project code as errors" OFF)

find_package(TBB REQUIRED)

add_library(schlieren_warnings INTERFACE)
target_compile_options(schlieren_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  $<$<BOOL:${SCHLIEREN_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(Core)

if(SCHLIEREN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(Testing)
endif()
if(SCHLIEREN_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif()
