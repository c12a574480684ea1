# libFuzzer targets for the two readers of untrusted text: the problem loader and the plan reader.
# The top-level CMakeLists.txt includes this file before the modules when TENON_BUILD_FUZZERS is
# on, so every module is built with coverage instrumentation, AddressSanitizer and
# UndefinedBehaviorSanitizer too. scripts/fuzz.sh configures build-fuzz, builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TENON_BUILD_FUZZERS needs clang for libFuzzer: configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ (found ${CMAKE_CXX_COMPILER_ID})")
endif()

# clang's "undefined" group includes float-cast-overflow; every report aborts the run.
set(TENON_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all)
add_compile_options(-fsanitize=fuzzer-no-link ${TENON_FUZZ_SANITIZERS} -fno-omit-frame-pointer -g)
add_link_options(${TENON_FUZZ_SANITIZERS})

function(tenon_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(fuzz_${name} ${ARG_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPENDS} tenon_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE TENON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

tenon_fuzzer(problem SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_problem.cpp DEPENDS tenon::io)
tenon_fuzzer(plan SOURCES ${CMAKE_CURRENT_LIST_DIR}/fuzz_plan.cpp
  DEPENDS tenon::plan nlohmann_json::nlohmann_json)
