# The tracker on the recorded BROAD trials (tests/data/broad, unpacked into the build directory).
imud_add_test_suite(imud_fusion_data_tests
  broad_regression_test.cpp
  layered_reference_test.cpp
  # The slow, obvious layered filter the fast one is compared with (test-only).
  ${PROJECT_SOURCE_DIR}/tests/fusion/layered_reference.cpp
)
target_link_libraries(imud_fusion_data_tests PRIVATE imud::fusion imud::formats imud::sim)
imud_unity_build(imud_fusion_data_tests 8)
