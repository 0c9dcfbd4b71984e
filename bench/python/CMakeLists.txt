# The Python module `sphereflake` (pybind11, Debian's pybind11-dev), built beside the
# programs in build/python/: PYTHONPATH=build/python python3 -c "import sphereflake".
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(sphereflake_python MODULE sphereflake_module.cpp)
set_target_properties(sphereflake_python PROPERTIES OUTPUT_NAME sphereflake
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(sphereflake_python PRIVATE sphereflake::backends sphereflake_commit)
