# The tracker on recorded BROAD trials (shared datasets; each test skips when they are absent).
imud_add_test_suite(imud_fusion_data_tests
  broad_regression_test.cpp
)
target_link_libraries(imud_fusion_data_tests PRIVATE imud::fusion imud::formats)
