tenon_module(scene
  SOURCES problem.cpp grasps.cpp problem_builder.cpp scene_check.cpp
  DEPENDS tenon::robot)
