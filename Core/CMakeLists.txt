add_library(schlieren_core
  src/beams/BeamMesh.cpp
  src/beams/BeamRefinement.cpp
  src/imager/Imager.cpp
  src/imager/LaunchRegion.cpp
  src/imager/SourceMap.cpp
  src/medium/Ambient.cpp
  src/medium/BSpline.cpp
  src/medium/CurvilinearColumns.cpp
  src/medium/CurvilinearMedium.cpp
  src/medium/GladstoneDale.cpp
  src/medium/Grid.cpp
  src/medium/IdealGas.cpp
  src/medium/GradedLevels.cpp
  src/medium/LevelCoefficients.cpp
  src/medium/LevelMedium.cpp
  src/medium/PrefilterInPlace.cpp
  src/medium/RefractiveIndex.cpp
  src/medium/ScatteredFit.cpp
  src/medium/SolidBodies.cpp
  src/medium/SplineColumns.cpp
  src/medium/Spectral.cpp
  src/medium/SplineMedium.cpp
  src/medium/SplineMediumSlabs.cpp
  src/medium/ValidMask.cpp
  src/medium/ValidMaskNodes.cpp
  src/modes/Bos.cpp
  src/modes/Interferometer.cpp
  src/optics/Cutoff.cpp
  src/optics/Optics.cpp
  src/rays/CurvilinearOwner.cpp
  src/rays/GradedPieces.cpp
  src/rays/LevelPieces.cpp
  src/rays/PieceTrace.cpp
  src/rays/RankRecords.cpp
  src/render/Render.cpp
  src/render/RenderBodies.cpp
  src/render/RenderCurvilinear.cpp
  src/render/RenderDistributed.cpp
  src/render/RenderDistributedCurvilinear.cpp
  src/render/RenderDistributedLevels.cpp
  src/render/RenderLevels.cpp
  src/render/RenderScattered.cpp
  src/render/RenderUniform.cpp
  src/rays/Trace.cpp
  src/scene/Scene.cpp
  src/sensor/Rasterizer.cpp
  src/sensor/Sensor.cpp
  src/support/FixedFilm.cpp
  src/support/Memory.cpp
)
add_library(schlieren::core ALIAS schlieren_core)
# The direct prefilter adds in one fixed order for every sample, so that a
# piece's coefficients are the whole volume's bit for bit: no fused
# multiply-adds that one code path takes and another does not.
set_source_files_properties(src/medium/PrefilterInPlace.cpp src/medium/LevelCoefficients.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(schlieren_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src) # the sources' own helpers (support/Describe.h)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
target_link_libraries(schlieren_core PUBLIC TBB::tbb PRIVATE PkgConfig::FFTW3 schlieren_warnings)
if(SCHLIEREN_NATIVE)
  target_compile_options(schlieren_core PUBLIC -march=native)
endif()
