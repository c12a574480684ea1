tenon_test(io SOURCES test_problem_yaml.cpp test_mesh.cpp DEPENDS tenon::io)
