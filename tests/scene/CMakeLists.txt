tenon_test(scene SOURCES test_grasps.cpp test_mesh_grasps.cpp test_problem.cpp test_problem_builder.cpp DEPENDS tenon::scene)
