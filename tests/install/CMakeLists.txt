# The installed library and command (cmake --install, find_package(tenon)), and the Debian
# package (cpack -G DEB). Both install a copy of this build into a scratch folder; slow.
add_test(NAME install
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/install-scratch -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install PROPERTIES LABELS slow TIMEOUT 1500)

add_test(NAME deb_package
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test-deb.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/deb-scratch)
set_tests_properties(deb_package PROPERTIES LABELS slow TIMEOUT 1500)
