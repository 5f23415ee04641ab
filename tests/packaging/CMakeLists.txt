# What `cmake --install` puts on a machine: the files, the systemd unit, and the installed daemon
# serving the installed page.
add_test(NAME install_and_service COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_and_service PROPERTIES TIMEOUT 120)
