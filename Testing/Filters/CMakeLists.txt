# VTK C++ tests of vtkSchlierenImageFilter in GoogleTest: one ctest entry per
# case (gtest_discover_tests), so `ctest -j` spreads them over the cores.
find_package(GTest REQUIRED)
include(GoogleTest)

set(schlieren_baseline "${PROJECT_SOURCE_DIR}/Testing/Baseline/TestSchlierenImageFilter.png")
set(schlieren_test_temp "${CMAKE_CURRENT_BINARY_DIR}/Temporary")
file(MAKE_DIRECTORY "${schlieren_test_temp}")
# The plugin's generated XML (Plugin/CMakeLists.txt writes it and names it).
get_property(schlieren_plugin_xml GLOBAL PROPERTY SCHLIEREN_PLUGIN_XML)

# One test executable: its source, the VTK modules it needs beyond the common ones.
function(schlieren_filter_test name)
  add_executable(${name} ${name}.cxx)
  target_link_libraries(${name} PRIVATE
    Schlieren::Filters schlieren::core schlieren_warnings GTest::gtest GTest::gtest_main
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel ${ARGN})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Support")
  target_compile_definitions(${name} PRIVATE
    SCHLIEREN_BASELINE_PNG="${schlieren_baseline}"
    SCHLIEREN_TEST_TEMP="${schlieren_test_temp}"
    SCHLIEREN_PLUGIN_XML="${schlieren_plugin_xml}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS Filters)
endfunction()

# The thin-lens law, geometry, schlieren benches, the baseline image, progress,
# and every bad input and setting.
schlieren_filter_test(TestSchlierenImageFilter VTK::IOImage VTK::TestingRendering)
# Input routes: curvilinear and rectilinear grids, ideal gas, species, masks.
schlieren_filter_test(TestSchlierenGrids)
# Generated hostile inputs and settings, fixed seeds; TIMEOUT is the hang guard.
schlieren_filter_test(TestSchlierenFuzz)
# The plugin's generated XML against the filter: defaults, enumerations, groups
# and visibility hints.
schlieren_filter_test(TestSchlierenXml ParaView::VTKExtensionsCore)
# ImageWindow, the camera's counts (a 16-bit PNG round trip among them), the
# fill factor and the camera's bad settings.
schlieren_filter_test(TestSchlierenCamera VTK::IOImage)
# Output 1 computed only when asked for; the index built slab by slab.
schlieren_filter_test(TestSchlierenSourceMap VTK::FiltersCore)
# Density, pressure and temperature found by name; errors reported once that
# leave the filter usable.
schlieren_filter_test(TestSchlierenArrayNames VTK::FiltersCore)
# The outputs of the colour wheel, the interferometer and background-oriented schlieren.
schlieren_filter_test(TestSchlierenModes VTK::IOImage VTK::zlib)
# AMR hierarchies: faulty ones refused by level and block, sound ones rendered.
schlieren_filter_test(TestSchlierenAMR)
# Meshes graded toward a wall: nested levels, the one lattice, their refusals.
schlieren_filter_test(TestSchlierenGraded)
# Cell data at their cells' centroids: pyramids, concave polyhedra, polyhedra in pieces.
schlieren_filter_test(TestSchlierenCellShapes)
target_include_directories(TestSchlierenCellShapes PRIVATE "${PROJECT_SOURCE_DIR}/Filters")
# The lattice against the mesh: float points, a body's walls on nodes.
schlieren_filter_test(TestSchlierenCoverage)

# Rewrites the baseline from the current build, after a deliberate change:
#   cmake --build build --target schlieren_regenerate_baselines
add_custom_target(schlieren_regenerate_baselines
  COMMAND "${CMAKE_COMMAND}" -E env SCHLIEREN_WRITE_BASELINE=1
          $<TARGET_FILE:TestSchlierenImageFilter> --gtest_filter=Filter.MatchesTheBaselineImage
  DEPENDS TestSchlierenImageFilter
  COMMENT "Rewriting ${schlieren_baseline}")
