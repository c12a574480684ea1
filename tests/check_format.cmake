# The house style: every C++ file of the project is formatted as .clang-format says. Run as
#   cmake -DSOURCE_DIR=<repository> -DCLANG_FORMAT=<clang-format> -P check_format.cmake
# Fails naming the files that clang-format would change; `scripts/format.sh` formats them.
if(NOT CLANG_FORMAT)
  message(FATAL_ERROR "the format check needs clang-format (Debian package clang-format; "
                      "scripts/install-deps.sh installs it)")
endif()
file(GLOB_RECURSE sources
  ${SOURCE_DIR}/src/*.cpp ${SOURCE_DIR}/src/*.h
  ${SOURCE_DIR}/tests/*.cpp ${SOURCE_DIR}/tests/*.h
  ${SOURCE_DIR}/bench/*.cpp ${SOURCE_DIR}/bench/*.h
  ${SOURCE_DIR}/examples/*.cpp)
list(FILTER sources EXCLUDE REGEX "/node_modules/")
set(unformatted "")
foreach(file ${sources})
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror --style=file ${file}
                  RESULT_VARIABLE result OUTPUT_QUIET ERROR_QUIET)
  if(NOT result EQUAL 0)
    file(RELATIVE_PATH relative ${SOURCE_DIR} ${file})
    list(APPEND unformatted ${relative})
  endif()
endforeach()
list(LENGTH sources checked)
if(unformatted)
  list(JOIN unformatted "\n  " listing)
  message(FATAL_ERROR "clang-format would change these files (run scripts/format.sh):\n  ${listing}")
endif()
message(STATUS "format: all ${checked} C++ files follow .clang-format")
