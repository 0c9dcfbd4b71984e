# cmake --install: the headers, the core and backend libraries, the programs that were built,
# and a package config, so that another project can
#     find_package(sphereflake REQUIRED)
#     target_link_libraries(app PRIVATE sphereflake::backends)   # (or sphereflake::core)
# tests/consumer/ is such a project; tests/scripts/install_consumer.sh builds it against an
# install.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Every static library sphereflake_backends is made of (each layout's, with its per-ISA
# objects inside), exported under its own name, plus the two names users link.
set(sphereflake_libraries sphereflake_core sphereflake_backends sphereflake_skiparray_2005
    sphereflake_bruteforce sphereflake_embree sphereflake_simd_common sphereflake_skiparray
    sphereflake_flake_wide sphereflake_flake_procedural sphereflake_bvh)
set_target_properties(sphereflake_core PROPERTIES EXPORT_NAME core)
set_target_properties(sphereflake_backends PROPERTIES EXPORT_NAME backends)
install(TARGETS ${sphereflake_libraries} EXPORT sphereflake_targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The image module, where core/image_codec.cpp looks for it (relative to BINDIR, or here).
install(TARGETS sphereflake_image_io LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sphereflake)
foreach(program sphereflake sphereflake_bench)
    if(TARGET ${program})
        install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    endif()
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/ DESTINATION include/sphereflake/core
    FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_SOURCE_DIR}/backends/registry.h
    DESTINATION include/sphereflake/backends)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/sphereflake)
install(EXPORT sphereflake_targets NAMESPACE sphereflake:: DESTINATION ${config_dir}
    FILE sphereflake-targets.cmake)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/sphereflake-config.cmake.in
    ${PROJECT_BINARY_DIR}/sphereflake-config.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sphereflake-config-version.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sphereflake-config.cmake
    ${PROJECT_BINARY_DIR}/sphereflake-config-version.cmake DESTINATION ${config_dir})
