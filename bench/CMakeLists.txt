# Benchmark programs; built by default, run by scripts/bench.sh (never by the test suite).
function(tenon_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(bench_${name} ${ARG_SOURCES})
  target_link_libraries(bench_${name} PRIVATE ${ARG_DEPENDS} benchmark::benchmark tenon_warnings)
  target_compile_definitions(bench_${name} PRIVATE TENON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

file(GLOB bench_files ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${bench_files})
  include(${f})
endforeach()
