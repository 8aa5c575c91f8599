# Google Benchmark micro-benchmarks (measure only; not in the test suite).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(undex_micro_bench micro_bench.cpp)
  target_link_libraries(undex_micro_bench PRIVATE undex_solver benchmark::benchmark)
endif()
