tenon_test(plan SOURCES test_plan_json.cpp test_files.cpp DEPENDS tenon::plan)
