tenon_test(cli SOURCES test_cli.cpp DEPENDS tenon::plan)
add_dependencies(test_cli tenon)
