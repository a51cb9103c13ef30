# Browser tests of the page: node + playwright-core (web/node_modules, `npm ci`) driving Debian's
# headless chromium against a real `legtune serve` on a loopback port. They exit 77 (skipped) when
# chromium or the npm packages are missing; ./test installs both.
find_program(NODE_EXECUTABLE node)
if(NOT NODE_EXECUTABLE)
  message(STATUS "node not found: the browser tests (tests/e2e) are not registered")
  return()
endif()
# Each registered file by name (add yours here once it passes under ctest).
set(e2e_tests ${CMAKE_CURRENT_SOURCE_DIR}/tuning.test.mjs ${CMAKE_CURRENT_SOURCE_DIR}/sessions.test.mjs
              ${CMAKE_CURRENT_SOURCE_DIR}/activities.test.mjs ${CMAKE_CURRENT_SOURCE_DIR}/clinic-session.test.mjs
              ${CMAKE_CURRENT_SOURCE_DIR}/cross-origin.test.mjs ${CMAKE_CURRENT_SOURCE_DIR}/virtual-leg.test.mjs
              ${CMAKE_CURRENT_SOURCE_DIR}/protocol.test.mjs ${CMAKE_CURRENT_SOURCE_DIR}/colour.test.mjs
              ${CMAKE_CURRENT_SOURCE_DIR}/layout.test.mjs)
foreach(file ${e2e_tests})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME e2e_${name}
           COMMAND ${NODE_EXECUTABLE} ${file} --legtune $<TARGET_FILE:legtune_cli>)
  # One browser test at a time: each starts a server and a chromium, and 2 cores are shared.
  set_tests_properties(e2e_${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS e2e
                                              RESOURCE_LOCK legtune_browser)
endforeach()
