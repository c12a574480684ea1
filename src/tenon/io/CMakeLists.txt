find_package(OpenSSL REQUIRED)
tenon_module(io
  SOURCES problem_yaml.cpp problem_writer.cpp plan_file.cpp
  DEPENDS tenon::scene tenon::planners
  PRIVATE_DEPENDS yaml-cpp nlohmann_json::nlohmann_json OpenSSL::Crypto)
