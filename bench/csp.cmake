tenon_benchmark(csp SOURCES bench_csp.cpp DEPENDS tenon::csp)
