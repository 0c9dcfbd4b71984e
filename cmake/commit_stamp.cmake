# Writes OUT (a header defining SPHEREFLAKE_COMMIT) from `git describe` of SOURCE, at every
# build, touching the header only when the text changes: the benchmark context then names the
# commit the binary was built from, "+dirty" when the tree had uncommitted changes.
execute_process(COMMAND git -C "${SOURCE}" describe --always --dirty=+dirty --abbrev=12
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE status)
if(NOT status EQUAL 0 OR commit STREQUAL "")
    set(commit "unknown (not a git checkout)")
endif()
file(CONFIGURE OUTPUT "${OUT}" CONTENT "#define SPHEREFLAKE_COMMIT \"${commit}\"\n")
