tenon_test(validate SOURCES test_validate.cpp DEPENDS tenon::validate tenon::planners tenon::io)
add_dependencies(test_validate tenon)
