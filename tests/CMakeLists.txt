# One GoogleTest executable per library; end-to-end tests run the real binaries.
function(imud_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  imud_target_defaults(${name})
  # Every suite includes GoogleTest and most include Eigen: parse them once per suite, not per file.
  target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>)
  target_link_libraries(${name} PRIVATE Eigen3::Eigen)
  # What several suites share: temporary directories, the configuration error reader.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    IMUD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    IMUD_BINARY_DIR="${PROJECT_BINARY_DIR}"
    IMUD_BROAD_DIR="${IMUD_BROAD_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)
endfunction()

foreach(suite fusion fusion_data calib formats sim serial)
  add_subdirectory(${suite})
endforeach()
add_subdirectory(daemon)
add_subdirectory(drivers)
add_subdirectory(hid)
add_subdirectory(e2e)
add_subdirectory(web)
add_subdirectory(packaging)
add_subdirectory(mqtt)
add_subdirectory(man)
