# The chair's execution (PlaybackSlow) takes a few seconds more: a ctest entry of its own.
set(tenon_slow_cases_viewer "PlaybackSlow.*")
tenon_test(viewer SOURCES test_viewer.cpp test_playback.cpp DEPENDS tenon::viewer tenon::io)
add_dependencies(test_viewer tenon)
