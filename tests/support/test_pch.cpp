// Empty: the target it belongs to only makes the precompiled header the test suites share
// (tests/CMakeLists.txt, imud_add_test_pch).
