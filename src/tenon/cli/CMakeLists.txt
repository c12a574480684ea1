set(cli_modules tenon::experiments tenon::execution tenon::exchange tenon::validate tenon::viewer tenon::io tenon::domain)
tenon_declare_module(cli DEPENDS ${cli_modules})
add_executable(tenon main.cpp signals.cpp domain_report.cpp parameter_flags.cpp domains_command.cpp plan_command.cpp validate_command.cpp execute_command.cpp
  generate_command.cpp bench_command.cpp view_command.cpp render_command.cpp exchange_commands.cpp)
target_link_libraries(tenon PRIVATE ${cli_modules} CLI11::CLI11 nlohmann_json::nlohmann_json tenon_warnings)
set_target_properties(tenon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The README's library example, built so that it stays true.
add_executable(example_plan_chair ${PROJECT_SOURCE_DIR}/examples/plan_chair.cpp)
target_link_libraries(example_plan_chair PRIVATE tenon::planners tenon::io tenon_warnings)
set_target_properties(example_plan_chair PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
