# `cmake --install` installs the hlslc executable and a CMake package (lib/cmake/hlslc): find_package(hlslc)
# gives the imported executable hlslc::hlslc and hlslc_add_shaders() (cmake/HlslcShaders.cmake). Nothing else
# is installed (no libraries, no headers). In this tree, hlslc::hlslc and hlslc_add_shaders() work as well.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
add_executable(hlslc::hlslc ALIAS hlslc)
include(${CMAKE_CURRENT_LIST_DIR}/HlslcShaders.cmake)

install(TARGETS hlslc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(HLSLC_INSTALL_BINDIR ${CMAKE_INSTALL_BINDIR})
set(HLSLC_CMAKE_DIR lib/cmake/hlslc)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/hlslcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/package/hlslcConfig.cmake
                              INSTALL_DESTINATION ${HLSLC_CMAKE_DIR}
                              PATH_VARS HLSLC_INSTALL_BINDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/hlslcConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/hlslcConfig.cmake ${PROJECT_BINARY_DIR}/package/hlslcConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/HlslcShaders.cmake
        DESTINATION ${HLSLC_CMAKE_DIR})
