# Install beside ParaView's own layout, whatever the prefix: the library
# directory ParaView's libraries live in (Debian: lib/x86_64-linux-gnu), so the
# plugin lands in <libdir>/paraview-5.11/plugins/Schlieren/, where ParaView's
# executables look for plugins relative to themselves; and ParaView's Python
# directory (Debian: lib/python3/dist-packages) for the Python module.
# Included before GNUInstallDirs; a CMAKE_INSTALL_LIBDIR given by hand wins.

get_target_property(schlieren_pv_library ParaView::RemotingCore LOCATION)
get_filename_component(schlieren_pv_libdir "${schlieren_pv_library}" DIRECTORY)
file(RELATIVE_PATH schlieren_pv_libdir "${ParaView_PREFIX_PATH}" "${schlieren_pv_libdir}")
if(schlieren_pv_libdir MATCHES "^\\.\\./" OR schlieren_pv_libdir STREQUAL "")
  message(FATAL_ERROR "ParaView's libraries (${schlieren_pv_library}) lie outside its prefix "
    "(${ParaView_PREFIX_PATH}); set CMAKE_INSTALL_LIBDIR by hand.")
endif()
if(NOT DEFINED CMAKE_INSTALL_LIBDIR)
  set(CMAKE_INSTALL_LIBDIR "${schlieren_pv_libdir}" CACHE PATH
    "Object code libraries (lib), by default ParaView's own")
endif()

set(SCHLIEREN_PYTHON_DESTINATION "${PARAVIEW_PYTHONPATH}" CACHE PATH
  "Where the schlieren Python package is installed, under the prefix")
# ParaView's executables, for the plugin list they read (SchlierenPackaging.cmake).
set(SCHLIEREN_PARAVIEW_BINDIR "${ParaView_PREFIX_PATH}/bin")
