# Unity builds: a target's sources compiled a few at a time as one translation unit (CMake's
# UNITY_BUILD), so the headers they all include (Eigen, spdlog, Asio/Beast, nlohmann::json,
# GoogleTest) are parsed, and their templates instantiated and optimized, once per batch instead of
# once per file. scripts/test builds everything twice from nothing on CI, and most of that time was
# the same headers again in 70 small driver files, 21 Beast- and JSON-heavy daemon files and the
# test files. On by default, no option: CI gets it. The batches are small (3 to 12 files, fewer
# where the files are heavy) so that an edit to one file recompiles a few seconds more than the
# file alone, and a build still has enough batches to keep both cores of a small machine busy.
# Names that two files of a target defined alike in anonymous namespaces live in one header now;
# files left out: those with source-level compile options (the fuzzers' coverage flags,
# fuzz/CMakeLists.txt, and http_server.cpp's paths; CMake leaves them out itself), tty_baud.cpp
# (drivers/CMakeLists.txt) and a few test files (imud_unity_skip()).
function(imud_unity_build target batch_size)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch_size})
endfunction()

# imud_unity_skip(FILES…): test files compiled on their own, outside the batches, because a helper of
# theirs in an anonymous namespace (a kDeg, a decode_all) has the name of another file's helper in
# the same suite, often with another definition; renaming them would rewrite the assertions.
function(imud_unity_skip)
  set_source_files_properties(${ARGN} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endfunction()
