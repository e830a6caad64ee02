# Debian packages by CPack, from a build folder:  cpack -G DEB
#   paraview-schlieren      runtime: the plugin in <libdir>/paraview-X.Y/plugins/Schlieren/,
#                           its list Schlieren.plugins.xml, the Python package schlieren;
#                           postinst names the list in ParaView's paraview.conf
#                           (packaging/debian/postinst.in says why)
#   paraview-schlieren-dev  development: headers, static libraries, the CMake package
# Dependencies: dpkg-shlibdeps reads them off the binaries (ParaView's shlibs
# pin the exact ParaView build, as plugins need), plus those listed below.
# cpack refuses a build compiled for its own machine (SCHLIEREN_NATIVE=ON) and
# a packaging prefix other than ParaView's: see SchlierenCPackOptions.cmake.in.
set(SCHLIEREN_PACKAGE_CONTACT "Schlieren maintainers <schlieren@localhost>" CACHE STRING
  "Maintainer field of the Debian packages")

set(CPACK_PACKAGE_NAME "paraview-schlieren")
set(CPACK_PACKAGE_VENDOR "Schlieren")
set(CPACK_PACKAGE_CONTACT "${SCHLIEREN_PACKAGE_CONTACT}")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Computational schlieren and shadowgraph images of CFD fields for ParaView and VTK")
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
set(CPACK_PROJECT_CONFIG_FILE "${PROJECT_BINARY_DIR}/SchlierenCPackOptions.cmake")
# For SchlierenCPackOptions.cmake: CPack sees only CPACK_* variables.
set(CPACK_SCHLIEREN_NATIVE "${SCHLIEREN_NATIVE}")

set(CPACK_COMPONENT_DEVELOPMENT_DISPLAY_NAME "Headers, static libraries and CMake package")
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME "paraview-schlieren-dev")
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS "libtbb-dev, libfftw3-dev, pkg-config")
set(CPACK_COMPONENT_DEVELOPMENT_DESCRIPTION
  "find_package(Schlieren): Schlieren::Core (no VTK) and Schlieren::Filters (VTK).")
set(CPACK_COMPONENTS_ALL development)

if(SCHLIEREN_BUILD_PARAVIEW)
  # The plugin list as a line of paraview.conf: relative to ParaView's executables.
  set(CPACK_PACKAGING_INSTALL_PREFIX "${ParaView_PREFIX_PATH}")
  set(CPACK_SCHLIEREN_PARAVIEW_PREFIX "${ParaView_PREFIX_PATH}")
  file(RELATIVE_PATH SCHLIEREN_PLUGINS_XML_FROM_BINDIR "${SCHLIEREN_PARAVIEW_BINDIR}"
    "${ParaView_PREFIX_PATH}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/Schlieren.plugins.xml")
  set(schlieren_scripts)
  foreach(script IN ITEMS postinst postrm)
    configure_file("${PROJECT_SOURCE_DIR}/packaging/debian/${script}.in"
      "${PROJECT_BINARY_DIR}/packaging/debian/${script}" @ONLY)
    list(APPEND schlieren_scripts "${PROJECT_BINARY_DIR}/packaging/debian/${script}")
  endforeach()

  set(CPACK_COMPONENT_RUNTIME_DISPLAY_NAME "ParaView plugin and Python module")
  set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "LoadDistributedPlugin('Schlieren') in pvpython; Tools > Manage Plugins in the GUI; \
from schlieren import vtkSchlierenImageFilter.")
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME "paraview-schlieren")
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3-paraview")
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA ${schlieren_scripts})
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
  set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS "paraview-dev, ${CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS}")
  set(CPACK_COMPONENT_DEVELOPMENT_DEPENDS runtime)
  set(CPACK_COMPONENTS_ALL runtime development)
endif()

configure_file("${PROJECT_SOURCE_DIR}/cmake/SchlierenCPackOptions.cmake.in"
  "${PROJECT_BINARY_DIR}/SchlierenCPackOptions.cmake" @ONLY)
include(CPack)
