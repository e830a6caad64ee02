# The filter's Python module: the package `schlieren` (Wrapping/Python/schlieren)
# holding the wrapped VTK module SchlierenFilters, which links the filter and
# the core statically, as the plugin does. For VTK pipelines in pvpython:
#   from schlieren import vtkSchlierenImageFilter
# Installed under SCHLIEREN_PYTHON_DESTINATION (ParaView's Python directory);
# in the build tree under build/${SCHLIEREN_PYTHON_DESTINATION}.
vtk_module_wrap_python(
  MODULES ${schlieren_modules}
  TARGET Schlieren::SchlierenPython
  WRAPPED_MODULES schlieren_python_wrapped
  PYTHON_PACKAGE schlieren
  MODULE_DESTINATION "${SCHLIEREN_PYTHON_DESTINATION}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  BUILD_STATIC OFF
  INSTALL_HEADERS OFF
  COMPONENT runtime)
if(NOT schlieren_python_wrapped)
  message(FATAL_ERROR "Schlieren::Filters could not be wrapped for Python.")
endif()

set(schlieren_python_init "${CMAKE_CURRENT_SOURCE_DIR}/Wrapping/Python/schlieren/__init__.py")
configure_file("${schlieren_python_init}"
  "${CMAKE_BINARY_DIR}/${SCHLIEREN_PYTHON_DESTINATION}/schlieren/__init__.py" COPYONLY)
install(FILES "${schlieren_python_init}"
  DESTINATION "${SCHLIEREN_PYTHON_DESTINATION}/schlieren"
  COMPONENT runtime)
