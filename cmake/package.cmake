# The Debian package: cpack -G DEB in the build folder writes tenon_<version>_<arch>.deb, which
# installs under /usr what cmake --install installs. The run-time libraries it needs are found by
# dpkg-shlibdeps from the tenon command and the Python module; the rest is declared here.
set(CPACK_PACKAGE_NAME tenon)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "tenon maintainers <tenon@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Multi-robot grasp planning for sequential assembly")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(tenon_deb_depends "")
if(TENON_BUILD_PYTHON)
  # The module is built for this Python's ABI; numpy is imported when it returns arrays.
  set(python ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
  math(EXPR next_minor "${Python3_VERSION_MINOR} + 1")
  set(python_next ${Python3_VERSION_MAJOR}.${next_minor})
  set(tenon_deb_depends "python3 (>= ${python}), python3 (<< ${python_next}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${tenon_deb_depends}")
# What find_package(tenon) needs (the headers and CMake packages of the module libraries'
# dependencies), what tenon render and tenon bench's plots start.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "libeigen3-dev, libfcl-dev, libassimp-dev, libqhull-dev, liburdfdom-dev, libyaml-cpp-dev, nlohmann-json3-dev, libssl-dev")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "chromium, gnuplot-nox")
include(CPack)
