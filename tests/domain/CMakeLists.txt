tenon_test(domain SOURCES test_domain.cpp test_body_pose_cache.cpp DEPENDS tenon::domain tenon::io)
