find_package(OpenSSL REQUIRED)
tenon_module(plan
  SOURCES plan_json.cpp files.cpp
  DEPENDS tenon::robot
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json OpenSSL::Crypto)
