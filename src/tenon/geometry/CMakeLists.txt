tenon_module(geometry
  SOURCES shape.cpp collision.cpp mesh.cpp mesh_ray.cpp solid_mesh.cpp
  DEPENDS tenon::core
  PRIVATE_DEPENDS fcl assimp::assimp)
