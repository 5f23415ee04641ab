# The tracker on the recorded BROAD trials (tests/data/broad, unpacked into the build directory).
imud_add_test_suite(imud_fusion_data_tests
  broad_regression_test.cpp
)
target_link_libraries(imud_fusion_data_tests PRIVATE imud::fusion imud::formats)
