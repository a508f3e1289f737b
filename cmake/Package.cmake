# Installation and the CMake package: find_package(fsdiff) gives the
# imported target fsdiff::fsdiff (the shared library and include/fsdiff/).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS fsdiff_shared EXPORT fsdiffTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/fsdiff DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fsdiffTargets NAMESPACE fsdiff:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fsdiff)
configure_package_config_file(cmake/fsdiffConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/fsdiffConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fsdiff)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fsdiffConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fsdiffConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/fsdiffConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fsdiff)
