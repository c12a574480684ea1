tenon_module(csp
  SOURCES model.cpp assignment.cpp search.cpp backtracking.cpp min_conflicts.cpp enumerate.cpp
          value_scores.cpp decomposed.cpp
  DEPENDS tenon::core)
