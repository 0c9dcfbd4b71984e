find_package(GTest REQUIRED)
include(GoogleTest)

# The 2005 reference scene lives beside the repository, in ../shared/reference.
set(SPHEREFLAKE_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/../shared/reference"
    CACHE PATH "Folder with the 2005 reference images and sphere list")

add_executable(sphereflake_test
    bench_smoke_test.cpp
    camera_test.cpp
    cli_runner.cpp
    cli_fuzz_test.cpp
    cli_test.cpp
    compare_test.cpp
    conformance_test.cpp
    diff_gate_test.cpp
    embree_test.cpp
    generator_test.cpp
    image_io_test.cpp
    output_integrity_test.cpp
    reference_image_test.cpp
    render_test.cpp
    random_rays.cpp
    test_support.cpp)
target_link_libraries(sphereflake_test PRIVATE
    sphereflake::backends OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json
    GTest::gtest GTest::gtest_main)
target_compile_definitions(sphereflake_test PRIVATE
    SPHEREFLAKE_REFERENCE_DIR="${SPHEREFLAKE_REFERENCE_DIR}"
    SPHEREFLAKE_CLI="$<TARGET_FILE:sphereflake>"
    SPHEREFLAKE_BENCH="$<TARGET_FILE:sphereflake_bench>")
add_dependencies(sphereflake_test sphereflake sphereflake_bench)
gtest_discover_tests(sphereflake_test DISCOVERY_TIMEOUT 60)
