cmake_minimum_required(VERSION 3.20)
project(imud VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(IMUD_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(IMUD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IMUD_BUILD_TESTS "Build the GoogleTest suites" ON)
option(IMUD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(IMUD_FUZZ "Build the fuzz harnesses as libFuzzer binaries (clang); otherwise they replay their corpora" OFF)

include(cmake/warnings.cmake)

# Every dependency comes from the system (Debian packages); nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(libserialport REQUIRED IMPORTED_TARGET libserialport)
pkg_check_modules(hidapi REQUIRED IMPORTED_TARGET hidapi-hidraw)

add_subdirectory(fusion)
add_subdirectory(calib)
add_subdirectory(formats)
add_subdirectory(sim)
add_subdirectory(drivers)
include(cmake/build_info.cmake)
add_subdirectory(daemon)
include(cmake/install.cmake)

if(IMUD_BUILD_TESTS OR IMUD_BUILD_BENCH)
  include(cmake/broad_data.cmake)
endif()

if(IMUD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
# After enable_testing(): python/ adds its pytest run to ctest.
include(cmake/python.cmake)

if(IMUD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
