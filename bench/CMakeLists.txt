# Benchmarks (scripts/bench): Google Benchmark for the cycle's cost, the loop's
# wakeup latency against cyclictest, and the report that collects the figures.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: bench/ is not built (scripts/bench installs libbenchmark-dev)")
  return()
endif()

add_executable(cycle_bench cycle_bench.cpp)
target_link_libraries(cycle_bench PRIVATE brake_gateway brake_plant brake_report brake_warnings benchmark::benchmark)

add_executable(latency_vs_cyclictest latency_vs_cyclictest.cpp)
target_link_libraries(latency_vs_cyclictest PRIVATE brake_runtime brake_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)

add_executable(bench_report bench_report.cpp)
target_link_libraries(bench_report PRIVATE brake_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
