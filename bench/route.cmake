# bench_route: the C++ route of bench/python_overhead.py, a plan by direct library calls with
# the time of each step (not a Google Benchmark program).
add_executable(bench_route ${CMAKE_CURRENT_LIST_DIR}/bench_route.cpp)
target_link_libraries(bench_route PRIVATE tenon::planners tenon::io tenon::plan tenon_warnings)
