tenon_test(execution SOURCES test_execution.cpp test_execution_check.cpp
  DEPENDS tenon::execution tenon::io tenon::validate nlohmann_json::nlohmann_json)
add_dependencies(test_execution tenon)
