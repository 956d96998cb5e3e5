# Benchmarks (Google Benchmark): built by default, not run by ctest.
