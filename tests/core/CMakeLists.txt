tenon_test(core SOURCES test_core.cpp DEPENDS tenon::core)
