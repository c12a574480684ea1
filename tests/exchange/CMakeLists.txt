tenon_test(exchange SOURCES test_exchange.cpp DEPENDS tenon::exchange tenon::io tenon::validate)
