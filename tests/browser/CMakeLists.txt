# The viewer page in headless Chromium (viewer.test.js), run by node's test runner against the
# built tenon. Needs Debian's nodejs and chromium and `npm ci` here (scripts/install-deps.sh).
find_program(TENON_NODE node)
if(TENON_NODE)
  add_test(NAME browser
    COMMAND ${CMAKE_COMMAND} -E env TENON_EXECUTABLE=$<TARGET_FILE:tenon>
            ${TENON_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/viewer.test.js
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
else()
  message(WARNING "node not found: the browser tests cannot run (install Debian's nodejs, or run "
    "scripts/install-deps.sh); ctest reports them as failed")
  add_test(NAME browser COMMAND ${CMAKE_COMMAND} -E false)
endif()
set_tests_properties(browser PROPERTIES LABELS browser TIMEOUT 1500)
