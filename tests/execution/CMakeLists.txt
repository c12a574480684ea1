tenon_test(execution SOURCES test_execution.cpp DEPENDS tenon::execution tenon::io tenon::validate)
add_dependencies(test_execution tenon)
