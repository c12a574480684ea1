tenon_test(robot SOURCES test_youbot.cpp test_robot_in_world.cpp DEPENDS tenon::robot)
