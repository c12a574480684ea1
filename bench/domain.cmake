tenon_benchmark(domain SOURCES bench_domain.cpp DEPENDS tenon::domain tenon::io)
