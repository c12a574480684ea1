# Installs this build into a scratch prefix, then configures, builds and runs the consumer
# project (tests/install/consumer) against the installed copy only, and runs the installed
# tenon command, its viewer included. Arguments: BUILD_DIR, SOURCE_DIR, SCRATCH, GENERATOR.
file(REMOVE_RECURSE ${SCRATCH})
set(prefix ${SCRATCH}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "${command}: exit ${status}\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

function(expect text what)
  string(FIND "${output}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${what}: expected '${text}' in:\n${output}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file include/tenon/planners/planner.h include/tenon/core/version.h
             lib/cmake/tenon/tenonConfig.cmake bin/tenon share/tenon/examples/chair.yaml)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
if(EXISTS ${prefix}/include/tenon/cli)
  message(FATAL_ERROR "the command's own headers (cli) are not the library's: not to install")
endif()

# Only the scratch prefix and the system: nothing of the build tree.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${SCRATCH}/consumer -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${SCRATCH}/consumer)
run(${SCRATCH}/consumer/consumer ${prefix}/share/tenon/examples/chair.yaml)
expect("chair: 11 operations" "consumer")
expect("stairs-1: 0 regrasps, valid" "consumer")

run(${prefix}/bin/tenon --version)
expect("tenon " "tenon --version")
# The viewer page is built into the command (three.js included), so the installed command
# writes it with no file of the source or build tree.
run(${prefix}/bin/tenon generate stairs 1 --out ${SCRATCH}/stairs-1.yaml)
run(${prefix}/bin/tenon view ${SCRATCH}/stairs-1.yaml --out ${SCRATCH}/stairs-1.html)
file(READ ${SCRATCH}/stairs-1.html page)
string(FIND "${page}" "THREE" three)
if(three EQUAL -1)
  message(FATAL_ERROR "the installed tenon view wrote a page without three.js")
endif()
message(STATUS "installed copy in ${prefix}: consumer built and run, tenon view works")
