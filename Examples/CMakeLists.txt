# A VTK C++ program using an installed Schlieren: a project of its own, outside
# this build. With the Debian package (prefix /usr) nothing needs setting:
#   cmake -S Examples -B build-examples
#   cmake --build build-examples
#   build-examples/schlieren_render_vti Data/demo_volume.vti shadowgraph.png
# For another prefix: -DCMAKE_PREFIX_PATH=<prefix>.
cmake_minimum_required(VERSION 3.16)
project(SchlierenExamples LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Schlieren::Filters, with the ParaView VTK it was built against; then the
# VTK modules this program uses from that same VTK.
find_package(Schlieren 0.1 REQUIRED COMPONENTS Filters)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOImage IOXML)

add_executable(schlieren_render_vti RenderVti.cxx)
target_link_libraries(schlieren_render_vti PRIVATE
  Schlieren::Filters VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::IOXML)
vtk_module_autoinit(TARGETS schlieren_render_vti
  MODULES Schlieren::Filters VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::IOXML)
