tenon_test(domain SOURCES test_domain.cpp DEPENDS tenon::domain tenon::io)
