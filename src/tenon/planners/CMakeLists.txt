tenon_module(planners
  SOURCES grasp_csp.cpp planner.cpp registry.cpp parameters.cpp combinations.cpp anytime.cpp naive.cpp
          plan_export.cpp exact.cpp
  DEPENDS tenon::domain tenon::csp tenon::plan)
