find_package(Qhull REQUIRED)

tenon_module(geometry
  SOURCES shape.cpp collision.cpp mesh.cpp mesh_ray.cpp solid_mesh.cpp convex_hull.cpp
  DEPENDS tenon::core
  PRIVATE_DEPENDS fcl assimp::assimp Qhull::qhull_r)
