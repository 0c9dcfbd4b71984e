# Fails when an ISA variant's objects hold instructions of a wider ISA: the "sse2" walks no
# VEX or EVEX instruction (any AVX), the "avx2" walks no AVX-512 register (zmm, k masks).
# Run by ctest: cmake -DISA=sse2|avx2 -DOBJECTS="a.o|b.o|" -DOBJDUMP=objdump -P this file.
if(ISA STREQUAL "sse2")
    # AT&T syntax: every AVX instruction is VEX/EVEX encoded and its mnemonic starts with v
    # (vmovaps, vaddps, vzeroupper, ...); SSE's never does.
    set(forbidden "\t(v[a-z0-9]+) ")
elseif(ISA STREQUAL "avx2")
    set(forbidden "%zmm[0-9]|%k[0-7][,}) ]|\\{%k[0-7]\\}")
else()
    message(FATAL_ERROR "ISA must be sse2 or avx2, got '${ISA}'")
endif()
string(REPLACE "|" ";" objects "${OBJECTS}")
set(checked 0)
foreach(object IN LISTS objects)
    if(object STREQUAL "")
        continue()
    endif()
    execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn ${object}
        OUTPUT_VARIABLE listing RESULT_VARIABLE status)
    if(NOT status EQUAL 0)
        message(FATAL_ERROR "${OBJDUMP} failed on ${object}")
    endif()
    string(REGEX MATCH "[^\n]*(${forbidden})[^\n]*" found "${listing}")
    if(found)
        message(FATAL_ERROR "${object} (the ${ISA} variant) holds a wider instruction:\n${found}")
    endif()
    math(EXPR checked "${checked} + 1")
endforeach()
if(checked EQUAL 0)
    message(FATAL_ERROR "no ${ISA} objects given")
endif()
message(STATUS "${checked} ${ISA} objects hold only ${ISA} instructions")
