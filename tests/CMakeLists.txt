# One precompiled header for every suite: GoogleTest and Eigen, which every suite includes, parsed
# once per build instead of once per suite (each suite made its own, 5-6 s of CPU apiece). A header
# precompiled at one optimization level is refused at another (clang: __OPTIMIZE__), so the sanitizer
# build, whose glue-code suites are compiled at -O0 (cmake/warnings.cmake), has a second one for those.
# Each is made by a target of one empty file with the suites' flags (imud_build_flags, GoogleTest,
# Eigen); a suite's own definitions and include directories do not reach the header.
function(imud_add_test_pch target)
  add_library(${target} OBJECT ${PROJECT_SOURCE_DIR}/tests/support/test_pch.cpp)
  target_link_libraries(${target} PRIVATE GTest::gtest Eigen3::Eigen)
  imud_target_defaults(${target})
  target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>)
endfunction()
imud_add_test_pch(imud_test_pch)
set(IMUD_TEST_PCH_GLUE imud_test_pch)
if(IMUD_SANITIZE AND IMUD_GLUE_UNOPTIMIZED)
  imud_add_test_pch(imud_test_pch_glue)
  imud_glue_code(imud_test_pch_glue)
  set(IMUD_TEST_PCH_GLUE imud_test_pch_glue)
endif()

# One GoogleTest executable per library; end-to-end tests run the real binaries.
# imud_add_test_suite(NAME [GLUE_CODE] SOURCES…): GLUE_CODE for the suites of glue code (command
# line, sockets, protocol text, drivers), compiled like that code (imud_glue_code()).
function(imud_add_test_suite name)
  cmake_parse_arguments(PARSE_ARGV 1 suite "GLUE_CODE" "" "")
  add_executable(${name} ${suite_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  imud_target_defaults(${name})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen)
  if(suite_GLUE_CODE)
    imud_glue_code(${name})
    target_precompile_headers(${name} REUSE_FROM ${IMUD_TEST_PCH_GLUE})
  else()
    target_precompile_headers(${name} REUSE_FROM imud_test_pch)
  endif()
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
