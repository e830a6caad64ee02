find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(schlieren_core_tests
  AnisotropicStepsTest.cpp
  BeamMeshTest.cpp
  BeamRefinementTest.cpp
  BosTest.cpp
  BatchedSamplingTest.cpp
  BSplineTest.cpp
  CurvilinearMediumTest.cpp
  CurvilinearOwnerTest.cpp
  CurvilinearPieceTest.cpp
  CurvilinearWindowTest.cpp
  CustomNumericsTest.cpp
  CutoffTest.cpp
  GradedColourTest.cpp
  GladstoneDaleTest.cpp
  ImagerTest.cpp
  InterferometerTest.cpp
  KnotAlignedStepsTest.cpp
  LensTest.cpp
  GradedLevelsTest.cpp
  LevelMediumTest.cpp
  LevelPieceMediumTest.cpp
  LevelPieceRenderTest.cpp
  LevelPiecesTest.cpp
  LevelQuietTest.cpp
  LevelStepsTest.cpp
  LevelThinBandTest.cpp
  PerturbedSourceTest.cpp
  PieceTraceTest.cpp
  LocalBeamsTest.cpp
  PrefilterInPlaceTest.cpp
  RayTest.cpp
  RefractiveIndexTest.cpp
  RenderBudgetTest.cpp
  RenderSceneTest.cpp
  ScatteredFitTest.cpp
  SchlierenTest.cpp
  SensorTest.cpp
  SolidBodiesTest.cpp
  SourceMapTest.cpp
  SpectralTest.cpp
  SplineMediumTest.cpp
  StepBoundsTest.cpp
  TraceBatchTest.cpp
  ValidMaskTest.cpp
  WindowTest.cpp
)
target_link_libraries(schlieren_core_tests PRIVATE schlieren::core GTest::gtest GTest::gtest_main
  schlieren_warnings)
# What the tests share with the benchmarks (Testing/Support/RayGrid.h).
target_include_directories(schlieren_core_tests PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Support")
# One ctest entry per test case, so `ctest -j` spreads them over the cores.
gtest_discover_tests(schlieren_core_tests DISCOVERY_TIMEOUT 60)

# Hostile inputs through the core's entry points (fixed seeds). The timeout is
# the hang guard: each case must end in InvalidInput or a sound image.
add_executable(schlieren_fuzz_tests FuzzTest.cpp)
target_link_libraries(schlieren_fuzz_tests PRIVATE schlieren::core GTest::gtest GTest::gtest_main
  schlieren_warnings)
gtest_discover_tests(schlieren_fuzz_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS Fuzz)
