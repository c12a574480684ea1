tenon_test(bad_inputs SOURCES test_bad_inputs.cpp test_plan_corruptions.cpp
           DEPENDS nlohmann_json::nlohmann_json)
add_dependencies(test_bad_inputs tenon)
