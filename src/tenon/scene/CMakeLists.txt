tenon_module(scene
  SOURCES problem.cpp grasps.cpp problem_builder.cpp
  DEPENDS tenon::robot)
