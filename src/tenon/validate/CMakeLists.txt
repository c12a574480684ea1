# The validator checks a plan from first principles: it sees the problem, the robot model, the
# collision layer and the plan document, and nothing of the solvers (domain, csp, planners). Its
# execution check reads the execution file itself and shares nothing with the execution module.
tenon_module(validate
  SOURCES validate.cpp execution_check.cpp reachability.cpp
  DEPENDS tenon::scene tenon::plan
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
