# Google Benchmark programs: integration speed, output sampling and CSV writing.
find_package(benchmark REQUIRED)
add_executable(hs_bench bench_simulator.cpp)
target_link_libraries(hs_bench PRIVATE hs_model benchmark::benchmark hs_warnings)
