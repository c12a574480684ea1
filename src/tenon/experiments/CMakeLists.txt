tenon_module(experiments
  SOURCES instances.cpp collision_share.cpp bench.cpp plots.cpp
  DEPENDS tenon::planners tenon::io tenon::validate
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
