tenon_module(robot
  SOURCES robot_model.cpp youbot.cpp robot_in_world.cpp registry.cpp
  DEPENDS tenon::geometry)
