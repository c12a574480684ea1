tenon_test(cli SOURCES test_cli.cpp test_exchange_cli.cpp DEPENDS tenon::plan tenon::planners)
add_dependencies(test_cli tenon)
