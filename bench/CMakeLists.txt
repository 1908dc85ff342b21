# The Google Benchmark suite (raypack_bench).
