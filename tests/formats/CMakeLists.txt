imud_add_test_suite(imud_formats_tests
  number_text_test.cpp
  euroc_csv_test.cpp
  tum_trajectory_test.cpp
  time_ranges_test.cpp
)
target_link_libraries(imud_formats_tests PRIVATE imud::formats)
imud_unity_build(imud_formats_tests 8)
