find_package(GTest REQUIRED)
include(GoogleTest)

# The 2005 program's pictures and level-3 sphere list travel with the tests (tests/data/README.md).
# Not a cache entry, so an old build folder cannot keep pointing elsewhere; the tests take
# $SPHEREFLAKE_REFERENCE_DIR at run time to use another copy.
set(SPHEREFLAKE_REFERENCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# A GoogleTest binary of the suite: the libraries, the paths it runs, its tests discovered.
# Extra arguments are more libraries to link.
function(sphereflake_test_binary target)
    target_link_libraries(${target} PRIVATE sphereflake::backends nlohmann_json::nlohmann_json
        GTest::gtest GTest::gtest_main ${ARGN})
    target_compile_definitions(${target} PRIVATE
        SPHEREFLAKE_REFERENCE_DIR="${SPHEREFLAKE_REFERENCE_DIR}"
        SPHEREFLAKE_CLI="$<TARGET_FILE:sphereflake>"
        SPHEREFLAKE_BENCH="$<TARGET_FILE:sphereflake_bench>"
        SPHEREFLAKE_VERSION_TEXT="${PROJECT_VERSION}")
    add_dependencies(${target} sphereflake sphereflake_bench)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endfunction()

add_executable(sphereflake_test
    blas_threads_test.cpp
    bench_smoke_test.cpp
    bvh_test.cpp
    camera_test.cpp
    cli_runner.cpp
    cli_fuzz_test.cpp
    cli_edges_test.cpp
    cli_test.cpp
    compare_test.cpp
    conformance_test.cpp
    embree_test.cpp
    flake_procedural_test.cpp
    flake_wide_test.cpp
    float_separation_test.cpp
    family_generator_test.cpp
    generator_test.cpp
    spd_placement_test.cpp
    export_test.cpp
    balls_scene_test.cpp
    heatmap_cli_test.cpp
    large_array_test.cpp
    layout_variants_test.cpp
    output_integrity_test.cpp
    stop_signal_test.cpp
    numbers_test.cpp
    reference_image_test.cpp
    render_test.cpp
    skiparray_isa_test.cpp
    random_rays.cpp
    test_support.cpp)
sphereflake_test_binary(sphereflake_test)

# The tests that check image files with OpenImageIO itself (an independent reader, and a
# writer of the odd files the program must refuse) are a binary of their own: linking
# OpenImageIO costs each test process half a second (core/image_codec.h), so the rest of the
# suite does not.
add_executable(sphereflake_image_test
    cost_map_test.cpp
    diff_gate_test.cpp
    image_io_test.cpp
    cli_runner.cpp
    random_rays.cpp
    test_support.cpp)
sphereflake_test_binary(sphereflake_image_test OpenImageIO::OpenImageIO)

# The ISA variants hold only their own ISA's instructions, whatever SPHEREFLAKE_NATIVE says
# (backends/common/isa_variants.cmake).
foreach(isa sse2 avx2)
    get_property(objects GLOBAL PROPERTY SPHEREFLAKE_ISA_OBJECTS_${isa})
    add_test(NAME IsaVariants.${isa}ObjectsHoldNoWiderInstruction
        COMMAND ${CMAKE_COMMAND} -DISA=${isa} "-DOBJECTS=${objects}"
            -DOBJDUMP=${CMAKE_OBJDUMP} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_isa_objects.cmake)
endforeach()

# The README's two-commit comparison in a scratch clone (bench/report.py touches no tracked
# file unless told to).
add_test(NAME Readme.TwoCommitComparisonRunsAsWritten
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/readme_two_commits.sh
        ${PROJECT_SOURCE_DIR} $<TARGET_FILE:sphereflake_bench>)
set_tests_properties(Readme.TwoCommitComparisonRunsAsWritten PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME Report.PlainBenchJsonIsReportedOrRefused
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report_plain_json.sh
        ${PROJECT_SOURCE_DIR} $<TARGET_FILE:sphereflake_bench>)
# An installed package and a separate project built against it (tests/consumer). A sanitized
# build installs sanitized libraries, which the consumer must link with the same runtime.
set(consumer_link_flags "")
if(SPHEREFLAKE_SANITIZE)
    list(JOIN sanitize_flags " " consumer_link_flags)  # the top level's, as one argument
endif()
add_test(NAME Install.AConsumerProjectBuildsAgainstThePackage
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/install_consumer.sh
        ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} "${consumer_link_flags}")
# Every fenced shell command of README.md and docs/ runs as written, at small sizes.
add_test(NAME Docs.EveryFencedCommandRunsAsWritten
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/doc_commands.py
        ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# docs/scale.md's table is its run's (bench/scale.json).
add_test(NAME Docs.ScaleTableIsItsRun
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/scale.py --check)
# The generated docs (docs/performance.md, README.md's table, the figures layouts.md quotes
# between its report.py markers) are what their run gives.
add_test(NAME Report.DocsAgreeWithTheirRun
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/report.py --check)

# The Python module (bench/python): its own tests, and the sweep example of docs/python.md run
# small.
if(SPHEREFLAKE_BUILD_PYTHON)
    add_test(NAME Python.ModuleTracesRendersAndRefuses
        COMMAND ${Python3_EXECUTABLE} -m unittest -v test_module
        WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    add_test(NAME Python.TheSweepExampleRuns
        COMMAND ${CMAKE_COMMAND} -E env SWEEP_LEVEL=3 SWEEP_RAYS=3000
            SWEEP_OUT=${CMAKE_CURRENT_BINARY_DIR}/sweep.png
            ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/python_sweep.py)
    set_tests_properties(Python.ModuleTracesRendersAndRefuses Python.TheSweepExampleRuns
        PROPERTIES ENVIRONMENT PYTHONPATH=${PROJECT_BINARY_DIR}/python)
endif()

# Under tools/sanitize the module is sanitized but the interpreter is not: AddressSanitizer's
# runtime must then be loaded first, with the C++ library whose exceptions it intercepts
# (else its __cxa_throw has nothing to call), and the interpreter's own never-freed memory is
# not a leak of ours. The tests that import the module get both; the rest keep leak detection.
if(SPHEREFLAKE_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
        OUTPUT_VARIABLE asan_library OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so.6
        OUTPUT_VARIABLE cxx_library OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(asan_runtime "${asan_library}:${cxx_library}")
    set(python_tests Docs.EveryFencedCommandRunsAsWritten)
    if(SPHEREFLAKE_BUILD_PYTHON)
        list(APPEND python_tests Python.ModuleTracesRendersAndRefuses
            Python.TheSweepExampleRuns)
    endif()
    set_property(TEST ${python_tests} APPEND PROPERTY ENVIRONMENT
        LD_PRELOAD=${asan_runtime} ASAN_OPTIONS=detect_leaks=0:exitcode=99)
endif()
