tenon_test(viewer SOURCES test_viewer.cpp DEPENDS tenon::viewer tenon::io)
add_dependencies(test_viewer tenon)
