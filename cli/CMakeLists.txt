configure_file(sphereflake_version.h.in ${CMAKE_CURRENT_BINARY_DIR}/sphereflake_version.h)

add_executable(sphereflake main.cpp compare_command.cpp diff_command.cpp export_command.cpp format.cpp
    info_command.cpp options.cpp progress.cpp render_command.cpp render_job.cpp
    standard_streams.cpp)
target_include_directories(sphereflake PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(sphereflake PRIVATE
    sphereflake::backends CLI11::CLI11 nlohmann_json::nlohmann_json)
