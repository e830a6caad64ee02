# Programs built against an installed Schlieren only, as a user's project
# would be: configured with CMAKE_PREFIX_PATH set to the install prefix.
#   TestInstalledCore      Schlieren::Core alone: no VTK in this directory
#   TestInstalledThinLens  Schlieren::Filters: the thin-lens law
#   schlieren_render_vti   Examples/, as it stands
# SCHLIEREN_SOURCE_DIR: the repository, for Examples/ and FilterTestSupport.h.
cmake_minimum_required(VERSION 3.16)
project(SchlierenInstallTests LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Schlieren 0.1 REQUIRED COMPONENTS Core)
# Found in the prefix under test, not in a build tree or elsewhere on the system.
foreach(prefix IN LISTS CMAKE_PREFIX_PATH)
  string(FIND "${Schlieren_DIR}" "${prefix}/" at)
  if(at EQUAL 0)
    set(schlieren_in_prefix TRUE)
  endif()
endforeach()
if(NOT schlieren_in_prefix)
  message(FATAL_ERROR "Schlieren found at ${Schlieren_DIR}, outside ${CMAKE_PREFIX_PATH}.")
endif()
if(TARGET VTK::CommonCore)
  message(FATAL_ERROR "find_package(Schlieren COMPONENTS Core) brought VTK in.")
endif()
add_executable(TestInstalledCore TestInstalledCore.cpp)
target_link_libraries(TestInstalledCore PRIVATE Schlieren::Core)

add_subdirectory("${SCHLIEREN_SOURCE_DIR}/Examples" examples)

find_package(Schlieren 0.1 REQUIRED COMPONENTS Filters)
find_package(GTest REQUIRED)
add_executable(TestInstalledThinLens TestInstalledThinLens.cxx)
target_include_directories(TestInstalledThinLens PRIVATE
  "${SCHLIEREN_SOURCE_DIR}/Testing/Filters" "${SCHLIEREN_SOURCE_DIR}/Testing/Support")
target_link_libraries(TestInstalledThinLens PRIVATE
  Schlieren::Filters Schlieren::Core VTK::CommonCore VTK::CommonDataModel
  VTK::CommonExecutionModel GTest::gtest GTest::gtest_main)
