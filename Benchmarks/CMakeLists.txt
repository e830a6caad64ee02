find_package(benchmark REQUIRED)

add_executable(schlieren_trace_benchmark TraceThroughput.cpp NaiveKernel.cpp)
target_link_libraries(schlieren_trace_benchmark PRIVATE schlieren::core benchmark::benchmark
  schlieren_warnings)

# Speed against error (run.sh drives it): every method family on the same
# scenes, timed on one core, errors against exact or converged references.
add_executable(schlieren_speed_error SpeedError.cpp Scenes.cpp Harness.cpp VtiReader.cpp)
target_link_libraries(schlieren_speed_error PRIVATE schlieren::core schlieren_warnings)

# This machine's single-core peak (float FMA, streaming read) and the trace
# kernel's throughput against it.
add_executable(schlieren_peak_probe PeakProbe.cpp)
target_link_libraries(schlieren_peak_probe PRIVATE schlieren::core schlieren_warnings)

add_executable(schlieren_quiet_benchmark QuietBricks.cpp)
target_link_libraries(schlieren_quiet_benchmark PRIVATE schlieren::core schlieren_warnings)

# Adaptive beam refinement on a thin spherical shell with caustics.
add_executable(schlieren_shell_refinement ShellRefinement.cpp Scenes.cpp Harness.cpp)
target_link_libraries(schlieren_shell_refinement PRIVATE schlieren::core schlieren_warnings)
