tenon_module(io
  SOURCES problem_yaml.cpp problem_writer.cpp
  DEPENDS tenon::scene
  PRIVATE_DEPENDS yaml-cpp)
