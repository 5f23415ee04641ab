# `cmake --install BUILD [--prefix /usr/local]`: the binaries, the live display's page and the two
# libraries it loads, the service (systemd unit, its user, an example config), the udev rules and
# the man pages.
include(GNUInstallDirs)

install(TARGETS imud imuctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(IMUD_SHARE_DIR ${CMAKE_INSTALL_FULL_DATADIR}/imud)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${IMUD_SHARE_DIR}/web)
# Only what the page loads from node_modules (three.js and uPlot), not the test tools.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/node_modules/three/build DESTINATION ${IMUD_SHARE_DIR}/node_modules/three
        OPTIONAL)
install(FILES ${PROJECT_SOURCE_DIR}/node_modules/three/examples/jsm/controls/OrbitControls.js
        DESTINATION ${IMUD_SHARE_DIR}/node_modules/three/examples/jsm/controls OPTIONAL)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/node_modules/uplot/dist DESTINATION ${IMUD_SHARE_DIR}/node_modules/uplot
        OPTIONAL)

set(IMUD_BIN_DIR ${CMAKE_INSTALL_FULL_BINDIR})
set(IMUD_DOC_DIR ${CMAKE_INSTALL_FULL_DOCDIR})
configure_file(${PROJECT_SOURCE_DIR}/packaging/systemd/imud.service.in ${PROJECT_BINARY_DIR}/imud.service @ONLY)
# systemd and udev read their own directories under /usr/lib or /lib, whatever the prefix.
set(IMUD_SYSTEMD_DIR /lib/systemd/system CACHE PATH "Where the systemd unit goes")
set(IMUD_SYSUSERS_DIR /usr/lib/sysusers.d CACHE PATH "Where the sysusers.d entry goes")
set(IMUD_UDEV_RULES_DIR /lib/udev/rules.d CACHE PATH "Where the udev rules go")
install(FILES ${PROJECT_BINARY_DIR}/imud.service DESTINATION ${IMUD_SYSTEMD_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/packaging/systemd/imud.sysusers DESTINATION ${IMUD_SYSUSERS_DIR} RENAME imud.conf)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/udev/70-imud-hid.rules ${PROJECT_SOURCE_DIR}/packaging/udev/70-imud-serial.rules
        DESTINATION ${IMUD_UDEV_RULES_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/packaging/systemd/imud.toml DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/daemon/PROTOCOL.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The man pages, as cmake/build_info.cmake made them from man/*.in.
install(FILES ${PROJECT_BINARY_DIR}/man/imud.8 DESTINATION ${CMAKE_INSTALL_MANDIR}/man8)
install(FILES ${PROJECT_BINARY_DIR}/man/imuctl.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_BINARY_DIR}/man/imud.toml.5 DESTINATION ${CMAKE_INSTALL_MANDIR}/man5)
