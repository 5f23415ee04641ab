imud_add_test_suite(imud_fusion_tests
  rotation_test.cpp
  euler_test.cpp
  swing_twist_test.cpp
  orthonormalize_test.cpp
  integrators_test.cpp
)
target_link_libraries(imud_fusion_tests PRIVATE imud::fusion)
