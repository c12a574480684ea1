set(tenon_slow_cases_urdf "ChainIkSlow.*:ChairUrdf.Reaches*:CellArms.ExactOptimum:CellArms.OneArm*")
tenon_test(urdf SOURCES test_urdf_reader.cpp test_chain_robot.cpp test_urdf_examples.cpp
                      test_reachability_map.cpp
           DEPENDS tenon::robot tenon::planners tenon::io tenon::validate)
