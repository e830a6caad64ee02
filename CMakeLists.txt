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
# The filter's Python module (`from schlieren import vtkSchlierenImageFilter`),
# for VTK pipelines in pvpython, beside the plugin's proxy.
option(SCHLIEREN_WRAP_PYTHON "Wrap the VTK filter for Python (needs SCHLIEREN_BUILD_PARAVIEW)" ON)

find_package(TBB REQUIRED)

# Warnings for this project's own code. The static libraries link it privately,
# which puts it into their exported interface: it is exported too
# (SchlierenInstall.cmake), empty outside this build.
add_library(schlieren_warnings INTERFACE)
target_compile_options(schlieren_warnings INTERFACE
  "$<BUILD_INTERFACE:-Wall;-Wextra;-Wpedantic;-Wshadow;$<$<BOOL:${SCHLIEREN_WARNINGS_AS_ERRORS}>:-Werror>>")

add_subdirectory(Core)

if(SCHLIEREN_BUILD_PARAVIEW)
  # Only what a server-side (XML) plugin and its tests need: the full set
  # would also ask for Qt's OpenGL development files.
  find_package(ParaView REQUIRED COMPONENTS
    RemotingCore RemotingServerManager RemotingClientServerStream ProcessXML WrapClientServer
    RemotingViews # the film's grey colour map (Plugin/SchlierenFilmLook.cxx)
    VTKExtensionsCore) # vtkPVXMLParser, for the XML test
  set(schlieren_vtk_python)
  if(SCHLIEREN_WRAP_PYTHON)
    set(schlieren_vtk_python Python WrappingPythonCore)
  endif()
  find_package(VTK REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel CommonMath FiltersCore IOImage TestingRendering
    ${schlieren_vtk_python})
  include(cmake/SchlierenParaViewLayout.cmake)
endif()
include(GNUInstallDirs)
set(SCHLIEREN_CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/Schlieren")

if(SCHLIEREN_BUILD_PARAVIEW)
  # Otherwise the plugin comes out as a static archive. The core, added above,
  # and the filter's module stay static libraries, linked into the plugin.
  set(BUILD_SHARED_LIBS ON)
  # The VTK module is built here rather than inside the plugin, so that it is
  # installed and exported for VTK C++ programs and can be wrapped for Python.
  vtk_module_scan(
    MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    REQUEST_MODULES Schlieren::Filters
    PROVIDES_MODULES schlieren_modules
    HIDE_MODULES_FROM_CACHE ON)
  vtk_module_build(
    MODULES ${schlieren_modules}
    PACKAGE Schlieren
    INSTALL_EXPORT SchlierenFilters
    HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/schlieren/vtk"
    ARCHIVE_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    CMAKE_DESTINATION "${SCHLIEREN_CMAKE_DESTINATION}"
    HIERARCHY_DESTINATION "${CMAKE_INSTALL_LIBDIR}/vtk/hierarchy/Schlieren"
    TARGETS_COMPONENT development
    HEADERS_COMPONENT development
    ENABLE_WRAPPING ON)

  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON
    PROVIDES_PLUGINS schlieren_plugins)
  # The build tree keeps build/lib/paraview-5.11/plugins/Schlieren/Schlieren.so
  # whatever the install layout (SchlierenParaViewLayout.cmake).
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
  # Schlieren.plugins.xml names the plugin for ParaView's plugin list, so that
  # LoadDistributedPlugin("Schlieren") finds it (see cmake/SchlierenPackaging.cmake).
  paraview_plugin_build(
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
    PLUGINS_FILE_NAME "Schlieren.plugins.xml"
    PLUGINS_COMPONENT runtime
    TARGET_COMPONENT runtime
    INSTALL_HEADERS OFF
    PLUGINS ${schlieren_plugins})
  unset(CMAKE_LIBRARY_OUTPUT_DIRECTORY)
  unset(CMAKE_ARCHIVE_OUTPUT_DIRECTORY)
  if(SCHLIEREN_WRAP_PYTHON)
    include(cmake/SchlierenPython.cmake)
  endif()
endif()

include(cmake/SchlierenInstall.cmake)
include(cmake/SchlierenPackaging.cmake)

if(SCHLIEREN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(Testing)
endif()
if(SCHLIEREN_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif()
