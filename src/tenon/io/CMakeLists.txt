tenon_module(io
  SOURCES problem_yaml.cpp
  DEPENDS tenon::scene
  PRIVATE_DEPENDS yaml-cpp)
