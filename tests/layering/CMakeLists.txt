# The module layering: every #include of src/tenon/<module>/ against the graph the top-level
# CMakeLists.txt declares and writes to module_graph.txt.
tenon_test(layering SOURCES test_layering.cpp layering.cpp)
