tenon_module(exchange
  SOURCES cost_network.cpp toulbar2.cpp value_map.cpp
  DEPENDS tenon::planners
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
