# The version and the commit the binaries are built from (the commit refreshed at every build)
# for the JSON outputs and the benchmark context: an interface target with the two headers.
add_custom_target(sphereflake_commit_stamp
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
            -DOUT=${PROJECT_BINARY_DIR}/stamp/commit_stamp.h
            -P ${CMAKE_CURRENT_LIST_DIR}/commit_stamp.cmake
    BYPRODUCTS ${PROJECT_BINARY_DIR}/stamp/commit_stamp.h
    COMMENT "Stamping the binaries with the git commit")
add_library(sphereflake_commit INTERFACE)
add_dependencies(sphereflake_commit sphereflake_commit_stamp)
target_include_directories(sphereflake_commit INTERFACE ${PROJECT_BINARY_DIR}/stamp)

configure_file(${CMAKE_CURRENT_LIST_DIR}/sphereflake_version.h.in ${PROJECT_BINARY_DIR}/stamp/sphereflake_version.h)

