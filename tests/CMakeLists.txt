# One test program per module: tenon_test(<module> SOURCES ... DEPENDS ... [LABEL quick|slow]).
#
# Every test is labelled quick or slow, so that `ctest -L quick` (scripts/test.sh --quick) gives an
# answer in a few minutes. Slow ones build the domains of the chair or of a Table I instance (seconds
# each) or plan on them. A whole program is slow when listed in tenon_slow_programs (or given LABEL
# slow); otherwise the gtest cases matching tenon_slow_cases_<module> run as a second ctest entry,
# <module>_slow, and the rest as <module>.
set(tenon_slow_programs domain validate)
set(tenon_slow_cases_planners "Chair.*:ChairMesh.*")
set(tenon_slow_cases_cli "Interrupt.*")
set(tenon_slow_cases_experiments "SmallInstance*:Bench.ShortRun*")
set(tenon_slow_cases_exchange "CoarseChair.*")
set(tenon_slow_cases_execution "ExecutionSlow.*:ExecutionCheckSlow.*")

function(tenon_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;DEPENDS" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main tenon_warnings)
  target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_${name} PRIVATE
    TENON_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TENON_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(label quick)
  if(ARG_LABEL)
    set(label ${ARG_LABEL})
  elseif(name IN_LIST tenon_slow_programs)
    set(label slow)
  endif()
  # One ctest entry per program (or two, quick and slow cases), so that expensive shared fixtures
  # (the chair's domains) are built once per program rather than once per test case.
  set(slow_cases "${tenon_slow_cases_${name}}")
  if(slow_cases AND label STREQUAL "quick")
    add_test(NAME ${name} COMMAND test_${name} --gtest_color=no "--gtest_filter=-${slow_cases}")
    add_test(NAME ${name}_slow COMMAND test_${name} --gtest_color=no "--gtest_filter=${slow_cases}")
    set_tests_properties(${name}_slow PROPERTIES TIMEOUT 1500 LABELS slow)
  else()
    add_test(NAME ${name} COMMAND test_${name} --gtest_color=no)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT 1500 LABELS ${label})
endfunction()

file(GLOB module_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${module_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The house style (.clang-format): fails naming every C++ file clang-format would change.
find_program(TENON_CLANG_FORMAT NAMES clang-format clang-format-14)
if(NOT TENON_CLANG_FORMAT)
  set(TENON_CLANG_FORMAT "")
endif()
add_test(NAME format COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -DCLANG_FORMAT=${TENON_CLANG_FORMAT} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
set_tests_properties(format PROPERTIES LABELS quick TIMEOUT 300)
