set(geometry_sources shape.cpp collision.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesh.cpp)
  list(APPEND geometry_sources mesh.cpp)
endif()
tenon_module(geometry
  SOURCES ${geometry_sources}
  DEPENDS tenon::core
  PRIVATE_DEPENDS fcl assimp::assimp)
