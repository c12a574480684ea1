set(tenon_slow_cases_urdf "ChainIkSlow.*")
tenon_test(urdf SOURCES test_urdf_reader.cpp test_chain_robot.cpp DEPENDS tenon::robot)
