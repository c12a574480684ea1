tenon_test(validate SOURCES test_validate.cpp DEPENDS tenon::validate tenon::planners)
add_dependencies(test_validate tenon)
