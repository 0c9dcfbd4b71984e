# sphereflake_bench: Google Benchmark suite, BM_Build/<backend>/level:N and
# BM_Trace/<backend>/level:N/rays:<kind>/workers:T.
find_package(benchmark REQUIRED)

# The commit the binary is built from, refreshed at every build (for the benchmark context).
add_custom_target(sphereflake_commit_stamp
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/commit_stamp.h
            -P ${CMAKE_CURRENT_SOURCE_DIR}/commit_stamp.cmake
    BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/commit_stamp.h
    COMMENT "Stamping the benchmark with the git commit")

add_executable(sphereflake_bench sphereflake_bench.cpp bench_context.cpp bench_rays.cpp)
add_dependencies(sphereflake_bench sphereflake_commit_stamp)
target_include_directories(sphereflake_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(sphereflake_bench PRIVATE
    SPHEREFLAKE_BUILD_TYPE="$<IF:$<CONFIG:>,unspecified,$<CONFIG>>"
    SPHEREFLAKE_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
target_link_libraries(sphereflake_bench PRIVATE sphereflake::backends benchmark::benchmark)
