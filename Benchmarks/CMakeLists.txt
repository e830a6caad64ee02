find_package(benchmark REQUIRED)

add_executable(schlieren_trace_benchmark TraceThroughput.cpp NaiveKernel.cpp)
target_link_libraries(schlieren_trace_benchmark PRIVATE schlieren::core benchmark::benchmark
  schlieren_warnings)
target_include_directories(schlieren_trace_benchmark PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Support")

# Speed against error (run.sh drives it): every method family on the same
# scenes, timed on one core, errors against exact or converged references.
add_executable(schlieren_speed_error SpeedError.cpp Scenes.cpp Harness.cpp VtiReader.cpp)
target_link_libraries(schlieren_speed_error PRIVATE schlieren::core schlieren_warnings)

# This machine's single-core peak (float FMA, streaming read) and the trace
# kernel's throughput against it.
add_executable(schlieren_peak_probe PeakProbe.cpp)
target_link_libraries(schlieren_peak_probe PRIVATE schlieren::core schlieren_warnings)
target_include_directories(schlieren_peak_probe PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Support")

add_executable(schlieren_curvilinear_build CurvilinearBuild.cpp)
target_link_libraries(schlieren_curvilinear_build PRIVATE schlieren::core schlieren_warnings)

add_executable(schlieren_quiet_benchmark QuietBricks.cpp)
target_link_libraries(schlieren_quiet_benchmark PRIVATE schlieren::core schlieren_warnings)

# Adaptive beam refinement on a thin spherical shell with caustics.
add_executable(schlieren_shell_refinement ShellRefinement.cpp Scenes.cpp Harness.cpp)
target_link_libraries(schlieren_shell_refinement PRIVATE schlieren::core schlieren_warnings)

# The filter end to end (needs the VTK build): time and resident peak.
if(TARGET Schlieren::Filters)
  add_executable(schlieren_filter_benchmark FilterScene.cxx)
  target_link_libraries(schlieren_filter_benchmark PRIVATE Schlieren::Filters schlieren::core
    schlieren_warnings
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore)
  # The filter tests' density bump (Testing/Support/DensityBump.h).
  target_include_directories(schlieren_filter_benchmark PRIVATE
    "${PROJECT_SOURCE_DIR}/Testing/Support")
endif()

# The prefilter, double whole-volume against float in place, and a medium build.
add_executable(schlieren_prefilter_benchmark PrefilterSpeed.cpp)
target_link_libraries(schlieren_prefilter_benchmark PRIVATE schlieren::core schlieren_warnings)

# A Gaussian bump's deflection map against the thin-object law, and its grid
# and density written as PLOT3D files for other programs.
add_executable(schlieren_thin_deflection ThinDeflection.cpp Scenes.cpp Harness.cpp)
target_link_libraries(schlieren_thin_deflection PRIVATE schlieren::core schlieren_warnings)

# The medium's build (slabs, prefilter, quiet map) against a Standard render.
add_executable(schlieren_build_share BuildShare.cpp Scenes.cpp Harness.cpp)
target_link_libraries(schlieren_build_share PRIVATE schlieren::core schlieren_warnings)

# The render end to end against the plain kernel on the same ray steps.
add_executable(schlieren_end_to_end EndToEnd.cpp NaiveKernel.cpp)
target_link_libraries(schlieren_end_to_end PRIVATE schlieren::core schlieren_warnings)
target_include_directories(schlieren_end_to_end PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Support")

# Zoomed films of the demo volume: time, rays and the launch region against
# the light that lands in the window.
add_executable(schlieren_zoom_launch ZoomLaunch.cpp VtiReader.cpp)
target_link_libraries(schlieren_zoom_launch PRIVATE schlieren::core schlieren_warnings)
target_include_directories(schlieren_zoom_launch PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Support")
# A 4 x zoom's CPU time against the full film's, uniform and curvilinear.
add_executable(schlieren_zoom_curvilinear ZoomCurvilinear.cpp VtiReader.cpp)
target_link_libraries(schlieren_zoom_curvilinear PRIVATE schlieren::core schlieren_warnings)
target_include_directories(schlieren_zoom_curvilinear PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Support")

# Nested levels of refinement through the multi-resolution medium against the
# uniform finest grid and the analytic field (the AMR scenes of amr.py).
add_executable(schlieren_levels_benchmark LevelsAmr.cpp)
target_link_libraries(schlieren_levels_benchmark PRIVATE schlieren::core schlieren_warnings)
target_include_directories(schlieren_levels_benchmark PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Support")

# Steps in cells along the ray on anisotropic cells against the smallest spacing.
add_executable(schlieren_anisotropic_steps AnisotropicSteps.cpp)
target_link_libraries(schlieren_anisotropic_steps PRIVATE schlieren::core schlieren_warnings)
