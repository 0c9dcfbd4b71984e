# sphereflake_isa_variants(TARGET SOURCES...): compiles SOURCES once per ISA into TARGET, so
# the default build (no -march) carries SSE2, AVX2 and AVX-512 walks and picks one at run
# time (backends/common/isa.h). Each copy gets its own namespace (SPHEREFLAKE_ISA_NS) and
# entry point (SPHEREFLAKE_KERNELS = <prefix>_<isa>); -ffp-contract=off comes with
# sphereflake::flags, so no variant contracts to FMA and the bits stay the same.
function(sphereflake_isa_variants target prefix)
    set(flags_sse2 -msse2)
    set(flags_avx2 -mavx2)
    set(flags_avx512 -mavx512f -mavx512bw -mavx512dq -mavx512vl)
    foreach(isa sse2 avx2 avx512)
        add_library(${target}_${isa} OBJECT ${ARGN})
        # -Wno-psabi: double lanes twice the register width (ray_lanes.h) are passed between
        # inline functions of one translation unit, never across an ABI boundary.
        target_compile_options(${target}_${isa} PRIVATE ${flags_${isa}} -Wno-psabi)
        target_compile_definitions(${target}_${isa} PRIVATE
            SPHEREFLAKE_ISA_NS=isa_${isa} SPHEREFLAKE_KERNELS=${prefix}_${isa})
        target_link_libraries(${target}_${isa} PRIVATE sphereflake::core)
        target_sources(${target} PRIVATE $<TARGET_OBJECTS:${target}_${isa}>)
    endforeach()
endfunction()
