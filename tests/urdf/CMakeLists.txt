set(tenon_slow_cases_urdf "ChainIkSlow.*:ChairUrdf.Reaches*:CellArms.ExactOptimum:CellArms.OneArm*:CellMobile.*:MobileUr5e.PlacementsReach*")
tenon_test(urdf SOURCES test_urdf_reader.cpp test_chain_robot.cpp test_urdf_examples.cpp
           test_urdf_gripper.cpp test_reachability_map.cpp
           DEPENDS tenon::robot tenon::planners tenon::io tenon::validate)
# The mobile robots' reachability maps are cached in the build folder, not the user's.
set_tests_properties(urdf urdf_slow PROPERTIES
                     ENVIRONMENT "TENON_CACHE_DIR=${PROJECT_BINARY_DIR}/reachability-cache")
