tenon_module(domain
  SOURCES domain.cpp body_pose_cache.cpp robot_collision.cpp
  DEPENDS tenon::scene)
