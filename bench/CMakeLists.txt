# Benchmarks arrive with issue 4 (Google Benchmark).
