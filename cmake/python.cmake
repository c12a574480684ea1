# The Python module `tenon` (src/python), built with pybind11 against Debian's Python 3
# (/usr/bin/python3, whose python3-numpy and python3-pytest the tests use), not against whatever
# python3 comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the tenon module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(tenon_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(tenon_python_default ON)
endif()
option(TENON_BUILD_PYTHON "Build the Python module tenon (needs pybind11-dev, python3-dev)"
       ${tenon_python_default})
if(TENON_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "TENON_BUILD_PYTHON needs pybind11 and Python 3's headers: apt-get install "
      "pybind11-dev python3-dev (scripts/install-deps.sh), or configure with -DTENON_BUILD_PYTHON=OFF")
  endif()
  # The module is a shared object that links the module libraries, so they are built as PIC.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  set(TENON_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
      "Where cmake --install puts the Python module, relative to the prefix")
endif()
