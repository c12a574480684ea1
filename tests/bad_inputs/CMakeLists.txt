tenon_test(bad_inputs SOURCES test_bad_inputs.cpp)
add_dependencies(test_bad_inputs tenon)
