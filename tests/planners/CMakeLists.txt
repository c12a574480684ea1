tenon_test(planners
  SOURCES test_conformance.cpp test_exactness.cpp test_chair.cpp test_mesh_parts.cpp
          test_registry.cpp test_exact.cpp
  DEPENDS tenon::planners tenon::io tenon::validate)
