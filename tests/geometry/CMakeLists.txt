tenon_test(geometry SOURCES test_collision.cpp DEPENDS tenon::geometry)
