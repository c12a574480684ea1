tenon_module(core
  SOURCES error.cpp math.cpp parallel.cpp random.cpp stop.cpp text.cpp
  DEPENDS Eigen3::Eigen)
target_include_directories(tenon_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
