add_library(sphereflake_core STATIC
    atomic_file.cpp
    blas_threads.cpp
    captured_stderr.cpp
    decimal.cpp
    temporary_registry.cpp
    backend.cpp
    backend_options.cpp
    camera.cpp
    cost_image.cpp
    cost_map.cpp
    flake.cpp
    image.cpp
    image_compare.cpp
    image_io.cpp
    memory.cpp
    renderer.cpp
    corner_camera.cpp
    nff_export.cpp
    scene_renderer.cpp
    scene.cpp
    shading.cpp)
add_library(sphereflake::core ALIAS sphereflake_core)
target_include_directories(sphereflake_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphereflake_core
    PUBLIC sphereflake::flags glm::glm TBB::tbb
    PRIVATE OpenImageIO::OpenImageIO ${CMAKE_DL_LIBS})
