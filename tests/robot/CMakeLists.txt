tenon_test(robot SOURCES test_youbot.cpp test_registry.cpp DEPENDS tenon::robot)
