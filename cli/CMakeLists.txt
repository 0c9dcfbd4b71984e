# The version and the commit the binaries are built from (the commit refreshed at every build)
# for the JSON outputs and the benchmark context: an interface target with the two headers.
add_custom_target(sphereflake_commit_stamp
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/stamp/commit_stamp.h
            -P ${CMAKE_CURRENT_SOURCE_DIR}/commit_stamp.cmake
    BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/stamp/commit_stamp.h
    COMMENT "Stamping the binaries with the git commit")
add_library(sphereflake_commit INTERFACE)
add_dependencies(sphereflake_commit sphereflake_commit_stamp)
target_include_directories(sphereflake_commit INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/stamp)

configure_file(sphereflake_version.h.in ${CMAKE_CURRENT_BINARY_DIR}/stamp/sphereflake_version.h)

add_executable(sphereflake main.cpp compare_command.cpp diff_command.cpp export_command.cpp format.cpp
    info_command.cpp json_identity.cpp options.cpp progress.cpp render_command.cpp render_job.cpp
    standard_streams.cpp)
target_link_libraries(sphereflake PRIVATE
    sphereflake::backends sphereflake_commit CLI11::CLI11 nlohmann_json::nlohmann_json)
