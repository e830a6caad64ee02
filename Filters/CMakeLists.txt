# The VTK module holding vtkSchlierenImageFilter. It is built into the ParaView
# plugin (Plugin/) and linked by the VTK C++ tests (Testing/Filters/).
vtk_module_add_module(Schlieren::Filters
  FORCE_STATIC # part of the plugin library: one file to load
  CLASSES vtkSchlierenImageFilter
  SOURCES SchlierenIndexSlabs.cxx SchlierenInputGrid.cxx SchlierenRefractiveIndex.cxx
  PRIVATE_HEADERS SchlierenIndexSlabs.h SchlierenInputGrid.h SchlierenRefractiveIndex.h)
# The core stays private: the filter's header shows VTK types only.
vtk_module_link(Schlieren::Filters PRIVATE schlieren::core schlieren_warnings)
