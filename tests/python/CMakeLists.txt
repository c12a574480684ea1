# The Python module's tests (pytest, Debian's python3-pytest and python3-numpy), run by ctest with
# the module of this build. Those marked slow (the chair: its domains take seconds to build) are
# a second entry, python_slow.
if(NOT TENON_BUILD_PYTHON)
  return()
endif()
set(python_environment
    PYTHONPATH=${PROJECT_BINARY_DIR}/python
    TENON_BINARY=$<TARGET_FILE:tenon>
    TENON_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    PYTHONDONTWRITEBYTECODE=1)
foreach(kind quick slow)
  set(name python)
  set(selection "not slow")
  if(kind STREQUAL "slow")
    set(name python_slow)
    set(selection "slow")
  endif()
  add_test(NAME ${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -m ${selection}
                   ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS ${kind} TIMEOUT 1500
                       ENVIRONMENT "${python_environment}")
endforeach()
