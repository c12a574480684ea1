tenon_module(planners
  SOURCES grasp_csp.cpp planner.cpp combinations.cpp anytime.cpp naive.cpp
  DEPENDS tenon::domain tenon::csp)
