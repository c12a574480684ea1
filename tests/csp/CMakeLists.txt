tenon_test(csp
  SOURCES test_model.cpp test_solvers.cpp test_stopping.cpp test_decomposed.cpp test_tree_elimination.cpp
  DEPENDS tenon::csp)
