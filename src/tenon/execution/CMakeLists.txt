# From a plan to its execution: which robot does what, in which order (team.h), and the motions
# between the planned configurations (OMPL), timed with the robot's velocity limits.
# OMPL's own package config also names Boost's development libraries, which the library itself
# does not need at link time; only the OMPL library and its headers are used.
find_path(TENON_OMPL_INCLUDE_DIR ompl/config.h PATH_SUFFIXES ompl-1.5 ompl REQUIRED)
find_library(TENON_OMPL_LIBRARY NAMES ompl REQUIRED)
tenon_module(execution
  SOURCES team.cpp world.cpp motion.cpp execute.cpp execution_json.cpp execution_read.cpp
    hand_off_timing.cpp
  DEPENDS tenon::scene tenon::plan
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
target_include_directories(tenon_execution SYSTEM PRIVATE ${TENON_OMPL_INCLUDE_DIR})
target_link_libraries(tenon_execution PRIVATE ${TENON_OMPL_LIBRARY})
