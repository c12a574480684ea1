tenon_test(viewer SOURCES test_viewer.cpp test_playback.cpp DEPENDS tenon::viewer tenon::io)
add_dependencies(test_viewer tenon)
