# Google Benchmark programs. Run with --benchmark_format=json; see
# docs/performance.md for the figures and the commands that reproduce them.
add_executable(scene_bench scene_bench.cc)
target_link_libraries(scene_bench PRIVATE
  samp::scene samp::nav samp::furniture samp::server samp::cli_scene benchmark::benchmark)
