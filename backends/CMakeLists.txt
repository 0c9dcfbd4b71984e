# One target per backend, named after its key; the registry (sphereflake_backends) links
# them all.
add_library(sphereflake_backends STATIC registry.cpp)
add_library(sphereflake::backends ALIAS sphereflake_backends)

add_library(sphereflake_skiparray_2005 STATIC skiparray-2005/skiparray_2005.cpp)
add_library(sphereflake_bruteforce STATIC bruteforce/bruteforce.cpp)
foreach(backend skiparray_2005 bruteforce)
    target_link_libraries(sphereflake_${backend} PUBLIC sphereflake::core)
    target_link_libraries(sphereflake_backends PUBLIC sphereflake_${backend})
endforeach()

# Embree 3 (Debian 12's libembree-dev); only backends/embree/ sees its headers.
find_package(embree 3 REQUIRED)
add_library(sphereflake_embree STATIC embree/embree_api.cpp embree/embree_backend.cpp
    embree/embree_bvh_builder.cpp)
target_link_libraries(sphereflake_embree PUBLIC sphereflake::core PRIVATE embree)
target_link_libraries(sphereflake_backends PUBLIC sphereflake_embree)

# What the SIMD layouts share: ISA choice, option parsing; sphereflake_layout() (one call per
# layout: its glue, its walks once per ISA, linked into sphereflake_backends).
include(common/isa_variants.cmake)
add_library(sphereflake_simd_common STATIC common/isa.cpp common/layout_options.cpp)
target_link_libraries(sphereflake_simd_common PUBLIC sphereflake::core)

sphereflake_layout(skiparray KERNELS skip_kernels SOURCES skiparray/skiparray.cpp
    ISA_SOURCES skiparray/skip_walk.cpp skiparray/skip_build.cpp)
sphereflake_layout(flake_wide KERNELS wide_kernels SOURCES flake-wide/flake_wide.cpp
    ISA_SOURCES flake-wide/wide_walk.cpp flake-wide/wide_build.cpp)
# No sphere stored: each family placed during the walk (levels past any memory, 64-bit ids).
sphereflake_layout(flake_procedural KERNELS procedural_kernels
    SOURCES flake-procedural/flake_procedural.cpp
    ISA_SOURCES flake-procedural/procedural_walk.cpp)
# The generic SAH BVH layouts (bvh2, bvh4, bvh8): Embree's builder makes the tree (in
# backends/embree/embree_bvh_builder.cpp), these files hold the nodes and the build; the
# walks' entry points are SPHEREFLAKE_BVH_ENTRY(layout) (bvh_walk.h).
sphereflake_layout(bvh KERNELS bvh_kernels
    SOURCES bvh/bvh_build.cpp bvh/bvh_options.cpp bvh/bvh2.cpp bvh/bvh_wide.cpp
    ISA_SOURCES bvh/bvh2_walk.cpp bvh/bvh_wide_walk.cpp
    LINK sphereflake_embree)
