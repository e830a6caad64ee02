find_package(benchmark REQUIRED)

add_executable(schlieren_trace_benchmark TraceThroughput.cpp NaiveKernel.cpp)
target_link_libraries(schlieren_trace_benchmark PRIVATE schlieren::core benchmark::benchmark
  schlieren_warnings)
