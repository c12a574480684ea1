tenon_module(domain
  SOURCES domain.cpp robot_collision.cpp
  DEPENDS tenon::scene)
