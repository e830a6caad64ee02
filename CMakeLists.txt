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
# The VTK filter (Filters/) and the ParaView plugin (Plugin/), built against
# ParaView 5.11's own VTK.
option(SCHLIEREN_BUILD_PARAVIEW "Build the VTK filter and the ParaView plugin" ON)

find_package(TBB REQUIRED)

add_library(schlieren_warnings INTERFACE)
target_compile_options(schlieren_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  $<$<BOOL:${SCHLIEREN_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(Core)

if(SCHLIEREN_BUILD_PARAVIEW)
  # Only what a server-side (XML) plugin and its tests need: the full set
  # would also ask for Qt's OpenGL development files.
  find_package(ParaView REQUIRED COMPONENTS
    RemotingCore RemotingServerManager RemotingClientServerStream ProcessXML WrapClientServer
    RemotingViews # the film's grey colour map (Plugin/SchlierenFilmLook.cxx)
    VTKExtensionsCore) # vtkPVXMLParser, for the XML test
  find_package(VTK REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel CommonMath IOImage TestingRendering)
  # Otherwise the plugin comes out as a static archive. The core, added above,
  # stays a static library and is linked into the plugin.
  set(BUILD_SHARED_LIBS ON)
  include(GNUInstallDirs)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON
    PROVIDES_PLUGINS schlieren_plugins)
  paraview_plugin_build(
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
    PLUGINS ${schlieren_plugins})
endif()

if(SCHLIEREN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(Testing)
endif()
if(SCHLIEREN_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif()
