# The replay viewer's browser tests (viewer.test.mjs): Debian's headless Chromium driven by puppeteer-core under
# Node.js, on the replays that tests/survival/replay/replay_programs.cmake records with the real programs.
# Included from tests/CMakeLists.txt. ctest runs them as the test viewer_browser (label viewer).
#
# EMBEVO_VIEWER_TESTS: AUTO (default) runs them when Node.js, Chromium and tests/viewer/node_modules are there
# and reports them skipped otherwise; ON requires all three (configuring fails without them: run
# scripts/install-deps.sh --viewer, which scripts/test.sh --viewer and .ci/run do); OFF leaves them out.
set(EMBEVO_VIEWER_TESTS AUTO CACHE STRING "Browser tests of the replay viewer: AUTO, ON or OFF")
set_property(CACHE EMBEVO_VIEWER_TESTS PROPERTY STRINGS AUTO ON OFF)

if(NOT EMBEVO_VIEWER_TESTS STREQUAL "OFF")
  set(viewer_tests "${CMAKE_CURRENT_LIST_DIR}")
  find_program(EMBEVO_NODE NAMES node nodejs)
  find_program(EMBEVO_CHROMIUM NAMES chromium chromium-browser PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT EMBEVO_CHROMIUM)
    find_program(EMBEVO_CHROMIUM NAMES chromium chromium-browser)
  endif()
  set(missing "")
  if(NOT EMBEVO_NODE)
    list(APPEND missing "Node.js")
  endif()
  if(NOT EMBEVO_CHROMIUM OR NOT EXISTS "${EMBEVO_CHROMIUM}")
    list(APPEND missing "Chromium")
  endif()
  if(NOT EXISTS "${viewer_tests}/node_modules/puppeteer-core/package.json")
    list(APPEND missing "tests/viewer/node_modules (npm ci)")
  endif()
  if(missing AND EMBEVO_VIEWER_TESTS STREQUAL "ON")
    string(REPLACE ";" ", " missing "${missing}")
    message(FATAL_ERROR "EMBEVO_VIEWER_TESTS=ON, but ${missing} missing: run scripts/install-deps.sh --viewer")
  endif()
  set(replays "${PROJECT_BINARY_DIR}/tests/replay_programs")
  if(EMBEVO_NODE)
    set(required 0)
    if(EMBEVO_VIEWER_TESTS STREQUAL "ON")
      set(required 1)
    endif()
    if(NOT EMBEVO_CHROMIUM)
      set(EMBEVO_CHROMIUM /usr/bin/chromium)  # not there: the test reports itself skipped
    endif()
    add_test(NAME viewer_browser
      COMMAND ${CMAKE_COMMAND} -E env
        "EMBEVO_VIEWER_DIR=${PROJECT_SOURCE_DIR}/examples/survival/viewer"
        "EMBEVO_REPLAY=${replays}/threads1/replay.replay" "EMBEVO_TRANSFER_REPLAY=${replays}/transfer/replay.replay"
        "EMBEVO_CHROMIUM=${EMBEVO_CHROMIUM}" "EMBEVO_VIEWER_REQUIRED=${required}"
        ${EMBEVO_NODE} --test-reporter=spec viewer.test.mjs
      WORKING_DIRECTORY "${viewer_tests}")
  else()
    add_test(NAME viewer_browser COMMAND ${CMAKE_COMMAND} -E echo "EMBEVO_VIEWER_SKIPPED: no Node.js")
  endif()
  set_tests_properties(viewer_browser PROPERTIES LABELS viewer TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "EMBEVO_VIEWER_SKIPPED"
    FIXTURES_REQUIRED "survival_record_out1;transfer_record_out")
endif()
