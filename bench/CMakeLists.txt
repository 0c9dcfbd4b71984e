# sphereflake_bench: Google Benchmark suite, BM_Build/<backend>/level:N and
# BM_Trace/<backend>/level:N/rays:<kind>/workers:T.
find_package(benchmark REQUIRED)

add_executable(sphereflake_bench sphereflake_bench.cpp bench_context.cpp bench_rays.cpp)
target_link_libraries(sphereflake_bench PRIVATE sphereflake_commit)
target_compile_definitions(sphereflake_bench PRIVATE
    SPHEREFLAKE_BUILD_TYPE="$<IF:$<CONFIG:>,unspecified,$<CONFIG>>"
    SPHEREFLAKE_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
target_link_libraries(sphereflake_bench PRIVATE sphereflake::backends benchmark::benchmark)
