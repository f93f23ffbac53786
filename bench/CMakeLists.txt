# Benchmarks (Google Benchmark). Run them by hand; they are not part of ctest.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: bench/ is skipped (apt install libbenchmark-dev)")
  return()
endif()
add_executable(bench_data bench_data.cpp)
target_link_libraries(bench_data PRIVATE xtas_core benchmark::benchmark)
target_compile_options(bench_data PRIVATE ${XTAS_WARNING_FLAGS})
