tenon_test(experiments SOURCES test_experiments.cpp DEPENDS tenon::experiments)
