tenon_benchmark(robot SOURCES bench_robot.cpp DEPENDS tenon::robot)
