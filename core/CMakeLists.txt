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
target_include_directories(sphereflake_core PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/sphereflake>)
# GLM's settings are part of the headers' meaning, so they go to every user; the warning and
# floating-point flags (sphereflake::flags) reach the project's own targets only.
target_compile_definitions(sphereflake_core PUBLIC GLM_FORCE_XYZW_ONLY GLM_FORCE_CTOR_INIT)
target_link_libraries(sphereflake_core
    PUBLIC $<BUILD_INTERFACE:sphereflake_flags> glm::glm TBB::tbb
    PRIVATE OpenImageIO::OpenImageIO ${CMAKE_DL_LIBS})
