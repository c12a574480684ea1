# The meshes of examples/chair-mesh.yaml are what scripts/make-chair-meshes.py writes, byte for byte.
find_program(TENON_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME chair_meshes COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -DOUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/chair_meshes -DPYTHON=${TENON_SYSTEM_PYTHON}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_chair_meshes.cmake)
set_tests_properties(chair_meshes PROPERTIES LABELS quick TIMEOUT 120)
