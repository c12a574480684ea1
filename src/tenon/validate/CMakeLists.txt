# The validator checks a plan from first principles: it sees the problem, the robot model, the
# collision layer and the plan document, and nothing of the solvers (domain, csp, planners).
tenon_module(validate
  SOURCES validate.cpp
  DEPENDS tenon::scene tenon::plan)
