# sphereflake_isa_variants(TARGET PREFIX SOURCES...): compiles SOURCES once per ISA into
# TARGET, so one build carries SSE2, AVX2 and AVX-512 walks and picks one at run time
# (backends/common/isa.h). Each copy gets its own namespace (SPHEREFLAKE_ISA_NS = isa_<isa>)
# and entry point (SPHEREFLAKE_KERNELS = PREFIX_<isa>), and exactly its ISA's flags:
# SPHEREFLAKE_NATIVE's -march=native does not reach it (the SPHEREFLAKE_ISA_VARIANT property,
# read by sphereflake::flags). -ffp-contract=off comes with sphereflake::flags, so no variant
# contracts to FMA and the bits stay the same.
function(sphereflake_isa_variants target prefix)
    set(flags_sse2 -msse2)
    set(flags_avx2 -mavx2)
    set(flags_avx512 -mavx512f -mavx512bw -mavx512dq -mavx512vl)
    foreach(isa sse2 avx2 avx512)
        add_library(${target}_${isa} OBJECT ${ARGN})
        set_target_properties(${target}_${isa} PROPERTIES SPHEREFLAKE_ISA_VARIANT ON)
        # -Wno-psabi: GCC notes that vector arguments wider than the baseline ISA's
        # registers change the calling convention; the walks pass lanes (simd_lanes.h,
        # ray_lanes.h) only between inline functions of one translation unit, never across
        # a library's or another variant's boundary.
        target_compile_options(${target}_${isa} PRIVATE ${flags_${isa}} -Wno-psabi)
        target_compile_definitions(${target}_${isa} PRIVATE
            SPHEREFLAKE_ISA_NS=isa_${isa} SPHEREFLAKE_KERNELS=${prefix}_${isa})
        target_link_libraries(${target}_${isa} PRIVATE sphereflake::core)
        target_sources(${target} PRIVATE $<TARGET_OBJECTS:${target}_${isa}>)
        # For the test that these objects hold no wider instruction ('|'-separated: a ';'
        # would split the test's argument).
        set_property(GLOBAL APPEND_STRING PROPERTY SPHEREFLAKE_ISA_OBJECTS_${isa}
            "$<JOIN:$<TARGET_OBJECTS:${target}_${isa}>,|>|")
    endforeach()
endfunction()
