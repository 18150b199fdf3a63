# Google Benchmark programs: integration speed, output sampling and CSV writing.
find_package(benchmark REQUIRED)
add_executable(hs_bench bench_simulator.cpp)
target_link_libraries(hs_bench PRIVATE hs_model benchmark::benchmark hs_warnings)

# The fit's accuracy table and timings (docs/performance.md); a plain program, not a Google Benchmark.
add_executable(hs_fit_accuracy fit_accuracy.cpp ../tests/fit_case.hpp)
target_link_libraries(hs_fit_accuracy PRIVATE hs_model hs_warnings)
