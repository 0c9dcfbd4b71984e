cmake_minimum_required(VERSION 3.25)
project(sphereflake VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Comparative sphereflake renderer: skip-array BVH against Embree")

# A Release build unless told otherwise, when this is the project being built (a project that
# adds this one with add_subdirectory keeps its own choice).
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Position-independent static libraries, so that the Python module (a shared object) can link
# them; -fno-semantic-interposition (sphereflake::flags) keeps calls within them direct.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(PROJECT_IS_TOP_LEVEL)
    set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

option(SPHEREFLAKE_NATIVE "Compile for this machine's CPU (-march=native); exactness is kept" OFF)
option(SPHEREFLAKE_BUILD_CLI "Build the sphereflake command-line program" ON)
option(SPHEREFLAKE_BUILD_BENCH "Build the sphereflake_bench suite" ${PROJECT_IS_TOP_LEVEL})
option(SPHEREFLAKE_BUILD_TESTS "Build the GoogleTest suite (needs the CLI and the bench)"
       ${PROJECT_IS_TOP_LEVEL})
option(SPHEREFLAKE_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-numpy)"
       ${PROJECT_IS_TOP_LEVEL})
option(SPHEREFLAKE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (tools/sanitize)" OFF)
if(SPHEREFLAKE_BUILD_TESTS AND NOT (SPHEREFLAKE_BUILD_CLI AND SPHEREFLAKE_BUILD_BENCH))
    message(FATAL_ERROR "SPHEREFLAKE_BUILD_TESTS needs SPHEREFLAKE_BUILD_CLI and "
        "SPHEREFLAKE_BUILD_BENCH (the tests run both); turn the tests off or those on")
endif()

find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO package names /usr/include/opencv4 in its exported include path
# although nothing of OpenCV is needed to use it; drop the path when OpenCV is absent.
if(NOT EXISTS /usr/include/opencv4)
    foreach(property INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
        get_target_property(dirs OpenImageIO::OpenImageIO ${property})
        if(dirs)
            list(REMOVE_ITEM dirs /usr/include/opencv4)
            set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${property} "${dirs}")
        endif()
    endforeach()
endif()
if(SPHEREFLAKE_BUILD_CLI OR SPHEREFLAKE_BUILD_TESTS)
    find_package(CLI11 REQUIRED)
    find_package(nlohmann_json 3 REQUIRED)
endif()

# Flags every target carries. Exact pictures are promised, so floating-point contraction
# stays off (an FMA changes rounding) and fast-math is never enabled.
add_library(sphereflake_flags INTERFACE)
add_library(sphereflake::flags ALIAS sphereflake_flags)
# -Wno-restrict: GCC 12 reports std::string concatenation falsely (GCC bug 105329).
# -march=native reaches every target but the ISA variants (SPHEREFLAKE_ISA_VARIANT, set by
# sphereflake_isa_variants()), which get exactly their own ISA's flags: the "sse2" walk is
# SSE2 on every build (tests/CMakeLists.txt checks its objects).
target_compile_options(sphereflake_flags INTERFACE
    -Wall -Wextra -Wpedantic -Wno-restrict -ffp-contract=off -fno-fast-math -fno-math-errno
    -fno-semantic-interposition
    $<$<AND:$<BOOL:${SPHEREFLAKE_NATIVE}>,$<NOT:$<BOOL:$<TARGET_PROPERTY:SPHEREFLAKE_ISA_VARIANT>>>>:-march=native>)
if(SPHEREFLAKE_SANITIZE)
    # Every error stops the program, so a test that trips a sanitizer fails.
    set(sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all
        -fno-omit-frame-pointer)
    target_compile_options(sphereflake_flags INTERFACE ${sanitize_flags})
    target_link_options(sphereflake_flags INTERFACE ${sanitize_flags})
endif()

add_subdirectory(core)
add_subdirectory(backends)
include(cmake/stamp.cmake)
if(SPHEREFLAKE_BUILD_CLI)
    add_subdirectory(cli)
endif()
if(SPHEREFLAKE_BUILD_BENCH)
    add_subdirectory(bench)
endif()
if(SPHEREFLAKE_BUILD_PYTHON)
    # Debian's Python, the one python3-numpy and pybind11-dev serve (a pyenv python3 first on
    # the PATH has neither); -DPython3_EXECUTABLE=... picks another.
    if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
        set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is for")
    endif()
    find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
    add_subdirectory(bench/python)
endif()
include(cmake/install.cmake)

if(SPHEREFLAKE_BUILD_TESTS)
    include(CTest)
    if(BUILD_TESTING)
        add_subdirectory(tests)
    endif()
endif()
