find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)

tenon_module(robot
  SOURCES robot_model.cpp youbot.cpp robot_in_world.cpp registry.cpp kinematic_chain.cpp urdf.cpp
          chain_robot.cpp chain_ik.cpp reachability_map.cpp urdf_model_type.cpp
  DEPENDS tenon::geometry
  PRIVATE_DEPENDS urdfdom::urdfdom_model console_bridge::console_bridge)
