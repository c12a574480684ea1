tenon_benchmark(urdf SOURCES bench_urdf.cpp DEPENDS tenon::robot tenon::domain tenon::io)
