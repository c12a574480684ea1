tenon_test(io SOURCES test_problem_yaml.cpp test_problem_writer.cpp test_mesh.cpp DEPENDS tenon::io)
