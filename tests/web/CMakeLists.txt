# The web server's pure parts: which files it serves, its configuration.
imud_add_test_suite(imud_web_tests GLUE_CODE http_files_test.cpp http_config_test.cpp)
target_link_libraries(imud_web_tests PRIVATE imud_daemon_core)
imud_unity_build(imud_web_tests 8)

# The live display, tested in a real browser: Debian's headless Chromium driven by playwright-core
# (node_modules, installed by scripts/deps.sh with npm ci) against the real imud on the simulator.
find_program(IMUD_NODE node)
if(NOT IMUD_NODE)
  message(WARNING "node not found: the web tests are not registered (scripts/deps.sh installs Node.js)")
  return()
endif()

add_test(NAME web_page_e2e
  COMMAND ${IMUD_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/page_e2e.mjs
          --imud $<TARGET_FILE:imud> --out ${CMAKE_CURRENT_BINARY_DIR}/page_e2e)
add_test(NAME web_http_e2e
  COMMAND ${IMUD_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/http_e2e.mjs
          --imud $<TARGET_FILE:imud> --out ${CMAKE_CURRENT_BINARY_DIR}/http_e2e)
add_test(NAME web_mag_coverage_e2e
  COMMAND ${IMUD_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mag_coverage_e2e.mjs
          --imud $<TARGET_FILE:imud> --imuctl $<TARGET_FILE:imuctl> --out ${CMAKE_CURRENT_BINARY_DIR}/mag_coverage_e2e)
# Each starts its own imud on free ports; the browser test is the heavy one, run it alone.
set_tests_properties(web_page_e2e PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
set_tests_properties(web_http_e2e PROPERTIES TIMEOUT 120)
set_tests_properties(web_mag_coverage_e2e PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# The page's copy of the batch calibration's sphere coverage, compared on the same vectors.
add_executable(imud_sphere_coverage_tool sphere_coverage_tool.cpp)
target_link_libraries(imud_sphere_coverage_tool PRIVATE imud::calib nlohmann_json::nlohmann_json)
imud_target_defaults(imud_sphere_coverage_tool)
add_test(NAME web_sphere_coverage_agreement
  COMMAND ${IMUD_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/sphere_coverage_agreement.mjs
          --tool $<TARGET_FILE:imud_sphere_coverage_tool>)
