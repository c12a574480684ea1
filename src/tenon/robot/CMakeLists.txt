tenon_module(robot
  SOURCES robot_model.cpp youbot.cpp registry.cpp
  DEPENDS tenon::geometry)
