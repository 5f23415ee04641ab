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
