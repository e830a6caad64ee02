# VTK C++ tests of vtkSchlierenImageFilter: one executable, one ctest entry per case.
add_executable(TestSchlierenImageFilter TestSchlierenImageFilter.cxx)
target_link_libraries(TestSchlierenImageFilter PRIVATE
  Schlieren::Filters schlieren::core schlieren_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOImage
  VTK::TestingRendering)

set(schlieren_filter_cases
  ThinLens ThinLensCellData ThinLensMillimetres ThinLensSpecies ThinLensDefaultAir
  NonZeroExtent ViewAxes ProgressAndAbort DefaultsAndPrintSelf OutOfRange FarFromOrigin UniformGridBlanking
  AccuracyPresets
  SchlierenKnifeEdge0 SchlierenKnifeEdge90 SchlierenKnifeEdgeMinusZ SchlierenDarkField
  NoArray MissingArray MultiComponent UnknownSpecies MissingMassFraction
  NaNDensity InfDensity NegativeDensity NonPositiveIndex TooMuchMemory BadResolution
  TooFewSamples BadSourceSize BadCutoff BadFocalLength BadStop DivergingThickLens)
foreach(case IN LISTS schlieren_filter_cases)
  add_test(NAME Filters.${case} COMMAND TestSchlierenImageFilter ${case})
  set_tests_properties(Filters.${case} PROPERTIES TIMEOUT 300 LABELS Filters)
endforeach()

set(schlieren_baseline "${PROJECT_SOURCE_DIR}/Testing/Baseline/TestSchlierenImageFilter.png")
set(schlieren_test_temp "${CMAKE_CURRENT_BINARY_DIR}/Temporary")
file(MAKE_DIRECTORY "${schlieren_test_temp}")
add_test(NAME Filters.Baseline
  COMMAND TestSchlierenImageFilter Baseline "${schlieren_baseline}" "${schlieren_test_temp}")
set_tests_properties(Filters.Baseline PROPERTIES TIMEOUT 300 LABELS Filters)

# Rewrites the baseline from the current build, after a deliberate change:
#   cmake --build build --target schlieren_regenerate_baselines
add_custom_target(schlieren_regenerate_baselines
  COMMAND TestSchlierenImageFilter Baseline "${schlieren_baseline}" "${schlieren_test_temp}" --write
  DEPENDS TestSchlierenImageFilter
  COMMENT "Rewriting ${schlieren_baseline}")

# Input routes: curvilinear and rectilinear grids, ideal gas, species, masks.
add_executable(TestSchlierenGrids TestSchlierenGrids.cxx)
target_link_libraries(TestSchlierenGrids PRIVATE
  Schlieren::Filters schlieren::core schlieren_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel)
set(schlieren_grid_cases
  StructuredIdentity StructuredAffine StructuredCurved StructuredCurvedCells StructuredLeftHanded
  CurvilinearIgnoresUniformOptions Rectilinear IdealGasConstant IdealGasSpecies
  SpeciesCoefficients ValidPointMask
  UnstructuredInput NoPressure BadTemperature SamePressureAndTemperature MixedAssociation
  UnknownSpeciesNoCoefficient
  BadSpeciesCoefficients MissingMolarMass FlatStructured FoldedStructured)
foreach(case IN LISTS schlieren_grid_cases)
  add_test(NAME Filters.${case} COMMAND TestSchlierenGrids ${case})
  set_tests_properties(Filters.${case} PROPERTIES TIMEOUT 300 LABELS Filters)
endforeach()

# Generated hostile inputs and settings, fixed seeds; TIMEOUT is the hang guard.
add_executable(TestSchlierenFuzz TestSchlierenFuzz.cxx)
target_link_libraries(TestSchlierenFuzz PRIVATE
  Schlieren::Filters schlieren::core schlieren_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel)
foreach(seed 1 2 3 4)
  add_test(NAME Filters.Fuzz${seed} COMMAND TestSchlierenFuzz ${seed} 60)
  set_tests_properties(Filters.Fuzz${seed} PROPERTIES TIMEOUT 300 LABELS Filters)
endforeach()

# The plugin's generated XML against the filter: defaults, enumerations, groups
# and visibility hints (Plugin/CMakeLists.txt writes the XML and names it).
get_property(schlieren_plugin_xml GLOBAL PROPERTY SCHLIEREN_PLUGIN_XML)
add_executable(TestSchlierenXml TestSchlierenXml.cxx)
target_link_libraries(TestSchlierenXml PRIVATE
  Schlieren::Filters schlieren::core schlieren_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel ParaView::VTKExtensionsCore)
foreach(case IN ITEMS Defaults Enumerations EnumRanges GroupsAndHints DetectsDrift)
  add_test(NAME Filters.Xml${case} COMMAND TestSchlierenXml ${case} "${schlieren_plugin_xml}")
  set_tests_properties(Filters.Xml${case} PROPERTIES TIMEOUT 300 LABELS Filters)
endforeach()

# ImageWindow, the camera's counts (a 16-bit PNG round trip among them), the
# fill factor and the camera's bad settings.
add_executable(TestSchlierenCamera TestSchlierenCamera.cxx)
target_link_libraries(TestSchlierenCamera PRIVATE
  Schlieren::Filters schlieren::core schlieren_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOImage)
foreach(case IN ITEMS Window WindowViews Counts PngRoundTrip FillFactor BadSettings)
  add_test(NAME Filters.Camera${case} COMMAND TestSchlierenCamera ${case} "${schlieren_test_temp}")
  set_tests_properties(Filters.Camera${case} PROPERTIES TIMEOUT 300 LABELS Filters)
endforeach()

# Output 1 computed only when asked for; the index built slab by slab.
add_executable(TestSchlierenSourceMap TestSchlierenSourceMap.cxx)
target_link_libraries(TestSchlierenSourceMap PRIVATE
  Schlieren::Filters schlieren::core schlieren_warnings
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore)
foreach(case IN ITEMS OnlyWhenRequested SlabsMatchTheWholeVolume BadSampleNamed)
  add_test(NAME Filters.SourceMap${case} COMMAND TestSchlierenSourceMap ${case})
  set_tests_properties(Filters.SourceMap${case} PROPERTIES TIMEOUT 300 LABELS Filters)
endforeach()
