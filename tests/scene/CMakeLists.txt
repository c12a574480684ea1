tenon_test(scene SOURCES test_grasps.cpp test_problem.cpp DEPENDS tenon::scene)
