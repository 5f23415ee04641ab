add_library(imud_formats
  src/line_reader.cpp
  src/number_text.cpp
  src/euroc_csv.cpp
  src/tum_trajectory.cpp
  src/text_file_writer.cpp
  src/valid_range.cpp
  src/regular_file.cpp
  src/time_ranges.cpp
)
add_library(imud::formats ALIAS imud_formats)
target_include_directories(imud_formats PUBLIC include)
target_link_libraries(imud_formats PUBLIC imud::fusion)
imud_target_defaults(imud_formats)
imud_unity_build(imud_formats 8)
