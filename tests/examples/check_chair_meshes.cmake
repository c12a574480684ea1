# Runs scripts/make-chair-meshes.py into OUTPUT_DIR and fails, naming the file, unless every mesh
# it writes equals the one in examples/meshes and no mesh there is left unwritten. Run as
#   cmake -DSOURCE_DIR=<repository> -DOUTPUT_DIR=<folder> -DPYTHON=/usr/bin/python3 -P ...
if(NOT PYTHON)
  message(FATAL_ERROR "the chair mesh check needs Debian's /usr/bin/python3 (package python3)")
endif()
file(REMOVE_RECURSE ${OUTPUT_DIR})
execute_process(COMMAND ${PYTHON} ${SOURCE_DIR}/scripts/make-chair-meshes.py ${OUTPUT_DIR}
                RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "scripts/make-chair-meshes.py failed (${result})")
endif()
file(GLOB written RELATIVE ${OUTPUT_DIR} ${OUTPUT_DIR}/*.stl)
file(GLOB checked_in RELATIVE ${SOURCE_DIR}/examples/meshes ${SOURCE_DIR}/examples/meshes/*.stl)
if(NOT written STREQUAL checked_in)
  message(FATAL_ERROR "the script writes [${written}], examples/meshes holds [${checked_in}]")
endif()
foreach(name ${written})
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUTPUT_DIR}/${name}
                          ${SOURCE_DIR}/examples/meshes/${name} RESULT_VARIABLE differs)
  if(differs)
    message(FATAL_ERROR "examples/meshes/${name} is not what scripts/make-chair-meshes.py writes; "
                        "run the script and commit its output")
  endif()
endforeach()
list(LENGTH written count)
message(STATUS "chair meshes: all ${count} STL files are what the script writes")
