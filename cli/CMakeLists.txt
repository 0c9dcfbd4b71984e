add_executable(sphereflake main.cpp compare_command.cpp diff_command.cpp export_command.cpp format.cpp
    info_command.cpp json_identity.cpp options.cpp progress.cpp render_command.cpp render_job.cpp render_json.cpp
    standard_streams.cpp)
target_link_libraries(sphereflake PRIVATE
    sphereflake::backends sphereflake_commit CLI11::CLI11 nlohmann_json::nlohmann_json)
