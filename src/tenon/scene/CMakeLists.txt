tenon_module(scene
  SOURCES problem.cpp grasps.cpp problem_builder.cpp scene_check.cpp work_estimate.cpp
  DEPENDS tenon::robot)
