tenon_test(geometry SOURCES test_collision.cpp test_mesh_ray.cpp test_solid_mesh.cpp test_convex_hull.cpp
           DEPENDS tenon::geometry)
