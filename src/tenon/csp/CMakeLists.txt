tenon_module(csp
  SOURCES model.cpp assignment.cpp search.cpp backtracking.cpp min_conflicts.cpp enumerate.cpp
          value_scores.cpp decomposed.cpp cluster_search.cpp tree_elimination.cpp
  DEPENDS tenon::core)
