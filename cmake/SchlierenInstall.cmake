# Install rules for the core and the CMake package. find_package(Schlieren)
# gives Schlieren::Core (static archive, no VTK; its users link TBB and FFTW,
# which the package config finds) and, where the VTK module was built,
# Schlieren::Filters (static archive of the VTK module, against ParaView's VTK;
# its targets come from vtk_module_build in the top-level CMakeLists.txt).
# Components: `runtime` (the plugin, the Python module) and `development`.
include(CMakePackageConfigHelpers)

add_library(Schlieren::Core ALIAS schlieren_core)
set_target_properties(schlieren_core PROPERTIES EXPORT_NAME Core)
target_include_directories(schlieren_core PUBLIC
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(schlieren_warnings PROPERTIES EXPORT_NAME BuildWarnings)
install(TARGETS schlieren_core schlieren_warnings EXPORT SchlierenCore
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT development)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/Core/include/schlieren"
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" COMPONENT development)
install(EXPORT SchlierenCore NAMESPACE Schlieren:: FILE SchlierenCoreTargets.cmake
  DESTINATION "${SCHLIEREN_CMAKE_DESTINATION}" COMPONENT development)
# The build tree's copy: the VTK module's build-tree export refers to it.
export(EXPORT SchlierenCore NAMESPACE Schlieren::
  FILE "${PROJECT_BINARY_DIR}/${SCHLIEREN_CMAKE_DESTINATION}/SchlierenCoreTargets.cmake")

# What the config needs to know about this build.
set(SCHLIEREN_CONFIG_HAS_FILTERS ${SCHLIEREN_BUILD_PARAVIEW})
set(SCHLIEREN_CONFIG_VTK_VERSION "")
set(SCHLIEREN_CONFIG_PARAVIEW_VERSION "")
if(SCHLIEREN_BUILD_PARAVIEW)
  set(SCHLIEREN_CONFIG_VTK_VERSION "${VTK_VERSION_MAJOR}.${VTK_VERSION_MINOR}")
  set(SCHLIEREN_CONFIG_PARAVIEW_VERSION "${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}")
endif()

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/SchlierenConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/${SCHLIEREN_CMAKE_DESTINATION}/SchlierenConfig.cmake"
  INSTALL_DESTINATION "${SCHLIEREN_CMAKE_DESTINATION}")
# 0.x: a new minor version may break the interface.
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/${SCHLIEREN_CMAKE_DESTINATION}/SchlierenConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/${SCHLIEREN_CMAKE_DESTINATION}/SchlierenConfig.cmake"
  "${PROJECT_BINARY_DIR}/${SCHLIEREN_CMAKE_DESTINATION}/SchlierenConfigVersion.cmake"
  DESTINATION "${SCHLIEREN_CMAKE_DESTINATION}" COMPONENT development)
