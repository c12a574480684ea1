add_executable(tenon main.cpp domains_command.cpp)
target_link_libraries(tenon PRIVATE tenon::io tenon::domain CLI11::CLI11
  nlohmann_json::nlohmann_json tenon_warnings)
