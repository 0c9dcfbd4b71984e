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

# sphereflake_layout(NAME KERNELS prefix [SOURCES host...] ISA_SOURCES per-isa...
#                    [LINK libraries...]): a SIMD layout in one call. Makes the static library
# sphereflake_NAME from the host SOURCES (the backend glue and any host-side build) and the
# ISA_SOURCES compiled once per ISA (the walk, a build that runs in lanes; KERNELS names their
# entry points, see sphereflake_isa_variants), links what every layout needs (core, the
# shared SIMD code) and LINK, and adds the library to sphereflake_backends, so the registry
# links it with no further edit.
function(sphereflake_layout name)
    cmake_parse_arguments(PARSE_ARGV 1 arg "" "KERNELS" "SOURCES;ISA_SOURCES;LINK")
    if(NOT arg_KERNELS OR NOT arg_ISA_SOURCES OR arg_UNPARSED_ARGUMENTS)
        message(FATAL_ERROR "sphereflake_layout(${name}): needs KERNELS and ISA_SOURCES; "
            "unexpected: ${arg_UNPARSED_ARGUMENTS}")
    endif()
    set(target sphereflake_${name})
    add_library(${target} STATIC ${arg_SOURCES})
    sphereflake_isa_variants(${target} ${arg_KERNELS} ${arg_ISA_SOURCES})
    target_link_libraries(${target} PUBLIC sphereflake::core sphereflake_simd_common ${arg_LINK})
    target_link_libraries(sphereflake_backends PUBLIC ${target})
endfunction()
