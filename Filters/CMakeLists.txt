# The VTK module holding vtkSchlierenImageFilter. It is built into the ParaView
# plugin (Plugin/) and linked by the VTK C++ tests (Testing/Filters/).
vtk_module_add_module(Schlieren::Filters
  FORCE_STATIC # part of the plugin library: one file to load
  CLASSES vtkSchlierenImageFilter
  SOURCES SchlierenAMRCheck.cxx SchlierenArrayNames.cxx SchlierenBackgroundImage.cxx SchlierenCellShape.cxx SchlierenDistributed.cxx
    SchlierenFilmSize.cxx
    SchlierenIndexSlabs.cxx SchlierenInputGrid.cxx SchlierenLevelInput.cxx SchlierenLevelsOnRanks.cxx SchlierenOutputs.cxx SchlierenPngCheck.cxx
    SchlierenRefractiveIndex.cxx SchlierenRender.cxx SchlierenRenderPieces.cxx
    SchlierenScatteredInput.cxx SchlierenMaskedPieces.cxx SchlierenScatteredPieces.cxx SchlierenGradedPieces.cxx
    SchlierenSceneInput.cxx
    SchlierenStretchedPieces.cxx
    SchlierenCurvilinearPieces.cxx
    SchlierenWholeGrid.cxx
  PRIVATE_HEADERS SchlierenAMRCheck.h SchlierenArrayNames.h SchlierenBackgroundImage.h SchlierenCellShape.h SchlierenDistributed.h
    SchlierenFilmSize.h
    SchlierenIndexSlabs.h SchlierenInputGrid.h SchlierenLevelInput.h SchlierenLevelsOnRanks.h SchlierenOutputs.h SchlierenPngCheck.h
    SchlierenRefractiveIndex.h SchlierenRender.h SchlierenRenderPieces.h
    SchlierenScatteredInput.h SchlierenMaskedPieces.h SchlierenScatteredPieces.h SchlierenGradedPieces.h SchlierenSceneInput.h SchlierenStretchedPieces.h SchlierenCurvilinearPieces.h SchlierenWholeGrid.h)
# The core stays private: the filter's header shows VTK types only.
vtk_module_link(Schlieren::Filters PRIVATE schlieren::core schlieren_warnings)
# The version GetVersion() reports (image sets record it beside each image).
vtk_module_definitions(Schlieren::Filters PRIVATE SCHLIEREN_VERSION="${PROJECT_VERSION}")
