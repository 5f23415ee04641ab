# Warnings and sanitizers, applied per target through imud_target_defaults().
add_library(imud_build_flags INTERFACE)
target_compile_options(imud_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(IMUD_WARNINGS_AS_ERRORS)
  target_compile_options(imud_build_flags INTERFACE -Werror)
endif()
if(IMUD_SANITIZE)
  target_compile_options(imud_build_flags INTERFACE -fsanitize=address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(imud_build_flags INTERFACE -fsanitize=address,undefined)
endif()

function(imud_target_defaults target)
  target_link_libraries(${target} PRIVATE imud_build_flags)
endfunction()

# In the sanitizer build, glue code (command line, sockets, protocol text, drivers, and the tests
# of those) is compiled at -O0: clang with ASan spends most of its time there optimizing the
# instrumented templates of CLI11, Asio, Beast and nlohmann::json, so -O0 halves its compile time
# (imuctl/main.cpp: 22 s of CPU at -O1, 8 s at -O0), and the speed of that code does not matter to
# the tests. The numeric libraries (fusion, sim, formats) and their tests stay at -O1. scripts/fuzz,
# whose long runs want every execution per second, turns this off.
option(IMUD_GLUE_UNOPTIMIZED "In sanitizer builds, compile the glue code at -O0 (builds twice as fast)" ON)
function(imud_glue_code target)
  if(IMUD_SANITIZE AND IMUD_GLUE_UNOPTIMIZED)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()
