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
    image_codec.cpp
    image_compare.cpp
    image_io.cpp
    image_names.cpp
    memory.cpp
    renderer.cpp
    corner_camera.cpp
    nff_export.cpp
    scene_renderer.cpp
    scene.cpp
    shading.cpp
    worker_threads.cpp)
add_library(sphereflake::core ALIAS sphereflake_core)
target_include_directories(sphereflake_core PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/sphereflake>)
# GLM's settings are part of the headers' meaning, so they go to every user; the warning and
# floating-point flags (sphereflake::flags) reach the project's own targets only.
target_compile_definitions(sphereflake_core PUBLIC GLM_FORCE_XYZW_ONLY GLM_FORCE_CTOR_INIT)
target_link_libraries(sphereflake_core
    PUBLIC $<BUILD_INTERFACE:sphereflake_flags> glm::glm TBB::tbb
    PRIVATE ${CMAKE_DL_LIBS})

# Image files: a module of their own, loaded on first use (core/image_codec.h), since
# Debian's OpenImageIO alone costs every process that links it half a second and 130 MB. It
# goes to LIBDIR/sphereflake in the build tree as in an install, so that a program finds it
# at the same place relative to its own folder (BINDIR) in both.
include(GNUInstallDirs)
add_library(sphereflake_image_io MODULE
    image_module/module.cpp
    image_module/oiio_compare.cpp
    image_module/oiio_cost_picture.cpp
    image_module/oiio_files.cpp
    captured_stderr.cpp
    image.cpp
    image_names.cpp)
target_include_directories(sphereflake_image_io PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sphereflake_image_io PRIVATE GLM_FORCE_XYZW_ONLY GLM_FORCE_CTOR_INIT)
target_link_libraries(sphereflake_image_io PRIVATE sphereflake_flags glm::glm
    OpenImageIO::OpenImageIO)
set(image_module_dir ${CMAKE_INSTALL_LIBDIR}/sphereflake)
set_target_properties(sphereflake_image_io PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${image_module_dir}
    CXX_VISIBILITY_PRESET hidden)
file(RELATIVE_PATH image_module_relative ${CMAKE_INSTALL_FULL_BINDIR}
    ${CMAKE_INSTALL_FULL_LIBDIR}/sphereflake)
set(image_module_file
    ${CMAKE_SHARED_MODULE_PREFIX}sphereflake_image_io${CMAKE_SHARED_MODULE_SUFFIX})
set_source_files_properties(image_codec.cpp PROPERTIES COMPILE_DEFINITIONS
    "SPHEREFLAKE_IMAGE_MODULE_RELATIVE=\"${image_module_relative}/${image_module_file}\";\
SPHEREFLAKE_IMAGE_MODULE_BUILD=\"$<TARGET_FILE:sphereflake_image_io>\";\
SPHEREFLAKE_IMAGE_MODULE_INSTALL=\"${CMAKE_INSTALL_FULL_LIBDIR}/sphereflake/${image_module_file}\"")
# Whatever links the core can read and write pictures once the module is built.
add_dependencies(sphereflake_core sphereflake_image_io)
