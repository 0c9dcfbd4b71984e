# sphereflake_bench: Google Benchmark suite, BM_Build/<backend>/level:N and
# BM_Trace/<backend>/level:N/rays:<kind>/threads:T.
find_package(benchmark REQUIRED)
add_executable(sphereflake_bench sphereflake_bench.cpp bench_rays.cpp)
target_link_libraries(sphereflake_bench PRIVATE sphereflake::backends benchmark::benchmark)
