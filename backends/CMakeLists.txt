# One target per backend, named after its key; the registry links them all.
add_library(sphereflake_skiparray_2005 STATIC skiparray-2005/skiparray_2005.cpp)
add_library(sphereflake_bruteforce STATIC bruteforce/bruteforce.cpp)
# What the SIMD layouts share: ISA choice, lanes, the lane-wise sphere test.
include(common/isa_variants.cmake)
add_library(sphereflake_simd_common STATIC common/isa.cpp common/walk_options.cpp)

add_library(sphereflake_skiparray STATIC skiparray/skiparray.cpp)
sphereflake_isa_variants(sphereflake_skiparray skip_kernels skiparray/skip_walk.cpp
    skiparray/skip_build.cpp)
target_link_libraries(sphereflake_skiparray PUBLIC sphereflake_simd_common)

add_library(sphereflake_flake_wide STATIC flake-wide/flake_wide.cpp)
sphereflake_isa_variants(sphereflake_flake_wide wide_kernels flake-wide/wide_walk.cpp
    flake-wide/wide_build.cpp)
target_link_libraries(sphereflake_flake_wide PUBLIC sphereflake_simd_common)

# No sphere stored: each family placed during the walk (levels past any memory, 64-bit ids).
add_library(sphereflake_flake_procedural STATIC flake-procedural/flake_procedural.cpp)
sphereflake_isa_variants(sphereflake_flake_procedural procedural_kernels
    flake-procedural/procedural_walk.cpp)
target_link_libraries(sphereflake_flake_procedural PUBLIC sphereflake_simd_common)

foreach(backend skiparray skiparray_2005 bruteforce simd_common flake_wide flake_procedural)
    target_link_libraries(sphereflake_${backend} PUBLIC sphereflake::core)
endforeach()

add_library(sphereflake_backends STATIC registry.cpp)
add_library(sphereflake::backends ALIAS sphereflake_backends)
target_link_libraries(sphereflake_backends PUBLIC
    sphereflake_skiparray sphereflake_skiparray_2005 sphereflake_bruteforce
    sphereflake_flake_wide sphereflake_flake_procedural)

# Embree 3 (Debian 12's libembree-dev); only backends/embree/ sees its headers.
find_package(embree 3 REQUIRED)
add_library(sphereflake_embree STATIC embree/embree_api.cpp embree/embree_backend.cpp
    embree/embree_bvh_builder.cpp)
target_link_libraries(sphereflake_embree PUBLIC sphereflake::core PRIVATE embree)
target_link_libraries(sphereflake_backends PUBLIC sphereflake_embree)

# The generic SAH BVH layouts (bvh2, bvh4, bvh8): Embree's builder makes the tree (in
# backends/embree/embree_bvh_builder.cpp), these files hold the nodes and the build; the
# walks are compiled once per ISA and picked at run time (bvh_dispatch.cpp).
add_library(sphereflake_bvh STATIC bvh/bvh_build.cpp bvh/bvh_options.cpp bvh/bvh2.cpp
    bvh/bvh_wide.cpp bvh/bvh_dispatch.cpp)
sphereflake_isa_variants(sphereflake_bvh bvh_kernels bvh/bvh2_walk.cpp bvh/bvh_wide_walk.cpp)
target_link_libraries(sphereflake_bvh PUBLIC sphereflake::core sphereflake_embree
    sphereflake_simd_common)
target_link_libraries(sphereflake_backends PUBLIC sphereflake_bvh)
