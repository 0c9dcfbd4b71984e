cmake_minimum_required(VERSION 3.25)
project(sphereflake VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Comparative sphereflake renderer: skip-array BVH against Embree")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SPHEREFLAKE_NATIVE "Compile for this machine's CPU (-march=native); exactness is kept" OFF)
option(SPHEREFLAKE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPHEREFLAKE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (tools/sanitize)" OFF)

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
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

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
    $<$<AND:$<BOOL:${SPHEREFLAKE_NATIVE}>,$<NOT:$<BOOL:$<TARGET_PROPERTY:SPHEREFLAKE_ISA_VARIANT>>>>:-march=native>)
target_compile_definitions(sphereflake_flags INTERFACE
    GLM_FORCE_XYZW_ONLY GLM_FORCE_CTOR_INIT)
if(SPHEREFLAKE_SANITIZE)
    # Every error stops the program, so a test that trips a sanitizer fails.
    set(sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all
        -fno-omit-frame-pointer)
    target_compile_options(sphereflake_flags INTERFACE ${sanitize_flags})
    target_link_options(sphereflake_flags INTERFACE ${sanitize_flags})
endif()

add_subdirectory(core)
add_subdirectory(backends)
add_subdirectory(cli)
add_subdirectory(bench)

if(SPHEREFLAKE_BUILD_TESTS)
    include(CTest)
    if(BUILD_TESTING)
        add_subdirectory(tests)
    endif()
endif()
