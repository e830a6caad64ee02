# The VTK module holding vtkSchlierenImageFilter. It is built into the ParaView
# plugin (Plugin/) and linked by the VTK C++ tests (Testing/Filters/).
vtk_module_add_module(Schlieren::Filters
  FORCE_STATIC # part of the plugin library: one file to load
  CLASSES vtkSchlierenImageFilter
  SOURCES SchlierenBackgroundImage.cxx SchlierenDistributed.cxx SchlierenIndexSlabs.cxx
    SchlierenInputGrid.cxx SchlierenOutputs.cxx SchlierenPngCheck.cxx SchlierenRefractiveIndex.cxx
    SchlierenRender.cxx SchlierenRenderPieces.cxx SchlierenSceneInput.cxx
  PRIVATE_HEADERS SchlierenBackgroundImage.h SchlierenDistributed.h SchlierenIndexSlabs.h
    SchlierenInputGrid.h SchlierenOutputs.h SchlierenPngCheck.h SchlierenRefractiveIndex.h
    SchlierenRender.h SchlierenRenderPieces.h SchlierenSceneInput.h)
# The core stays private: the filter's header shows VTK types only.
vtk_module_link(Schlieren::Filters PRIVATE schlieren::core schlieren_warnings)
