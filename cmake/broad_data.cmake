# The BROAD trials (tests/data/broad/broad.tar.xz, CC BY 4.0; see the README there) unpacked once per
# build directory, so the accuracy tests and benchmarks never depend on files outside the checkout.
# Sets IMUD_BROAD_DIR to the folder of trials.
set(IMUD_BROAD_ARCHIVE "${PROJECT_SOURCE_DIR}/tests/data/broad/broad.tar.xz")
set(IMUD_BROAD_DIR "${PROJECT_BINARY_DIR}/broad")
set(_imud_broad_stamp "${IMUD_BROAD_DIR}/.unpacked")
if(NOT EXISTS "${_imud_broad_stamp}" OR "${IMUD_BROAD_ARCHIVE}" IS_NEWER_THAN "${_imud_broad_stamp}")
  message(STATUS "Unpacking the BROAD trials into ${IMUD_BROAD_DIR}")
  file(REMOVE_RECURSE "${IMUD_BROAD_DIR}")
  file(ARCHIVE_EXTRACT INPUT "${IMUD_BROAD_ARCHIVE}" DESTINATION "${IMUD_BROAD_DIR}")
  file(TOUCH "${_imud_broad_stamp}")
endif()
set_property(DIRECTORY "${PROJECT_SOURCE_DIR}" APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${IMUD_BROAD_ARCHIVE}")
