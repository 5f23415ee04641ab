# The man pages against the programs: they render without warnings, and every option --help
# prints is in the page; the device URI text is the same in --help, README.md and the pages; and
# what a new user meets first (check_man.sh says what each check does).
foreach(check render options devices first)
  add_test(NAME man_${check} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_man.sh ${check} ${PROJECT_SOURCE_DIR}
           ${PROJECT_BINARY_DIR}/man $<TARGET_FILE:imud> $<TARGET_FILE:imuctl>)
  set_tests_properties(man_${check} PROPERTIES TIMEOUT 60)
endforeach()
