tenon_test(csp
  SOURCES test_model.cpp test_solvers.cpp test_stopping.cpp test_decomposed.cpp
  DEPENDS tenon::csp)
