# Google Benchmark programs; speed numbers come from here, never from timing assertions in tests.
add_executable(imud_fusion_bench
  integrators_bench.cpp
  filters_bench.cpp
)
target_link_libraries(imud_fusion_bench PRIVATE imud::fusion benchmark::benchmark_main)
imud_target_defaults(imud_fusion_bench)
