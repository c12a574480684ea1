# The Python module `tenon`: build/python/tenon.<abi>.so with its type stub, importable with
# PYTHONPATH=build/python, installed into TENON_PYTHON_INSTALL_DIR.
set(python_modules tenon::experiments tenon::validate tenon::io tenon::planners)
# NO_EXTRAS: no link-time optimization of the module; its code is not where the time goes.
pybind11_add_module(tenon_python NO_EXTRAS module.cpp errors.cpp problem.cpp domains.cpp plan.cpp
                    options.cpp planning.cpp watch.cpp)
target_link_libraries(tenon_python PRIVATE ${python_modules} tenon_warnings)
set(tenon_python_dir ${PROJECT_BINARY_DIR}/python)
set_target_properties(tenon_python PROPERTIES OUTPUT_NAME tenon
                      LIBRARY_OUTPUT_DIRECTORY ${tenon_python_dir})
configure_file(tenon.pyi ${tenon_python_dir}/tenon.pyi COPYONLY)

install(TARGETS tenon_python LIBRARY DESTINATION ${TENON_PYTHON_INSTALL_DIR})
install(FILES tenon.pyi DESTINATION ${TENON_PYTHON_INSTALL_DIR})
