# cmake --install: the public headers under include/tenon/, the module libraries, the tenon
# command, the examples, and a package config so that another project can
#   find_package(tenon REQUIRED)
#   target_link_libraries(app PRIVATE tenon::tenon)
include(CMakePackageConfigHelpers)

# The umbrella target: every module library.
set(tenon_library_modules ${TENON_MODULES})
list(REMOVE_ITEM tenon_library_modules cli)
add_library(tenon_library INTERFACE)
set_target_properties(tenon_library PROPERTIES EXPORT_NAME tenon)
foreach(module ${tenon_library_modules})
  target_link_libraries(tenon_library INTERFACE tenon_${module})
endforeach()
add_library(tenon::tenon ALIAS tenon_library)

set(tenon_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/tenon)
foreach(module ${tenon_library_modules})
  install(TARGETS tenon_${module} EXPORT tenonTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  # The command's headers (cli) are its own; every module header is the library's interface.
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/tenon/${module}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tenon/${module} FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/tenon/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tenon/core)
# Linked privately by every module for its warnings; exported only because static libraries
# carry their private link items. It adds nothing to a consumer's compile.
install(TARGETS tenon_warnings tenon_library EXPORT tenonTargets)
install(EXPORT tenonTargets NAMESPACE tenon:: DESTINATION ${tenon_cmake_dir})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tenonConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/tenonConfig.cmake
                              INSTALL_DESTINATION ${tenon_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tenonConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tenonConfig.cmake ${PROJECT_BINARY_DIR}/tenonConfigVersion.cmake
        DESTINATION ${tenon_cmake_dir})

install(TARGETS tenon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tenon/examples)
# The shipped robot descriptions (URDF), which examples name by relative path.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tenon/data/robots)
