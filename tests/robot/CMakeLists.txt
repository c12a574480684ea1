tenon_test(robot SOURCES test_youbot.cpp test_robot_in_world.cpp test_registry.cpp DEPENDS tenon::robot)
