add_library(schlieren_core
  src/Ambient.cpp
  src/BeamMesh.cpp
  src/BeamRefinement.cpp
  src/Bos.cpp
  src/BSpline.cpp
  src/CurvilinearMedium.cpp
  src/Cutoff.cpp
  src/GladstoneDale.cpp
  src/Grid.cpp
  src/IdealGas.cpp
  src/Imager.cpp
  src/Interferometer.cpp
  src/Memory.cpp
  src/Optics.cpp
  src/PrefilterInPlace.cpp
  src/Rasterizer.cpp
  src/RefractiveIndex.cpp
  src/Scene.cpp
  src/Sensor.cpp
  src/PieceTrace.cpp
  src/SourceMap.cpp
  src/SplineMedium.cpp
  src/SplineMediumSlabs.cpp
  src/Spectral.cpp
  src/Trace.cpp
  src/ValidMask.cpp
)
add_library(schlieren::core ALIAS schlieren_core)
target_include_directories(schlieren_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
target_link_libraries(schlieren_core PUBLIC TBB::tbb PRIVATE PkgConfig::FFTW3 schlieren_warnings)
if(SCHLIEREN_NATIVE)
  target_compile_options(schlieren_core PUBLIC -march=native)
endif()
