add_library(schlieren_core
  src/BeamMesh.cpp
  src/BSpline.cpp
  src/GladstoneDale.cpp
  src/Grid.cpp
  src/Imager.cpp
  src/Optics.cpp
  src/Rasterizer.cpp
  src/SplineMedium.cpp
  src/Trace.cpp
)
add_library(schlieren::core ALIAS schlieren_core)
target_include_directories(schlieren_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(schlieren_core PUBLIC TBB::tbb PRIVATE schlieren_warnings)
if(SCHLIEREN_NATIVE)
  target_compile_options(schlieren_core PUBLIC -march=native)
endif()
