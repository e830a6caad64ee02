# The ParaView plugin: vtkSchlierenImageFilter (the Filters module, built into
# the plugin library) and its server-manager XML. The library lands in
# <build>/lib/paraview-5.11/plugins/Schlieren/Schlieren.so.
paraview_add_plugin(Schlieren
  VERSION "${PROJECT_VERSION}"
  MODULES Schlieren::Filters
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML SchlierenImage.xml)
