# Sourced by the bench scripts. imud_release_build DIR TARGET...: configures a Release build of the
# daemon's programs in DIR (no tests, no Google Benchmark programs) from the source tree at $here
# (set by the sourcing script) and builds the given targets.
imud_release_build() {
  local dir=$1
  shift
  cmake -S "$here" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DIMUD_BUILD_TESTS=OFF \
    -DIMUD_BUILD_BENCH=OFF > /dev/null
  ninja -C "$dir" "$@"
}
