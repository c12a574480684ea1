tenon_test(robot SOURCES test_youbot.cpp DEPENDS tenon::robot)
