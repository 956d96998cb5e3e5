# Benchmarks (Google Benchmark): built by default, not run by ctest.
#   ./build/tests/bench/bench_solver --benchmark_filter=Settled10k
add_executable(bench_solver bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE jamscope::sim benchmark::benchmark)
target_compile_definitions(bench_solver PRIVATE
  JAMSCOPE_BENCH_DATA="${PROJECT_SOURCE_DIR}/../shared/bench/settled10k.data")
