tenon_module(scene
  SOURCES problem.cpp grasps.cpp
  DEPENDS tenon::robot)
