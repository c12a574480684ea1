tenon_module(robot
  SOURCES robot_model.cpp youbot.cpp
  DEPENDS tenon::geometry)
