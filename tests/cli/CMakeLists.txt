tenon_test(cli SOURCES test_cli.cpp DEPENDS tenon::io)
add_dependencies(test_cli tenon)
