# Google Benchmark programs. Run with --benchmark_format=json; see
# docs/performance.md for the figures and the commands that reproduce them.
add_executable(scene_bench scene_bench.cc)
target_link_libraries(scene_bench PRIVATE
  samp::scene samp::nav samp::furniture samp::server samp::cli_scene benchmark::benchmark)

# The neural engine (docs/performance.md, "Neural engine"): our MotionNet
# engine, per-character blending and libtorch (where installed) on the same
# weights, and GoalNet. SAMP_ARCH is printed with the results.
add_executable(motion_net_bench motion_net_bench.cc)
target_link_libraries(motion_net_bench PRIVATE samp::model benchmark::benchmark)
target_compile_definitions(motion_net_bench PRIVATE SAMP_ARCH_NAME="${SAMP_ARCH}")
include("${PROJECT_SOURCE_DIR}/tests/core/model/torch_reference.cmake")
if(Torch_FOUND)
  target_link_libraries(motion_net_bench PRIVATE samp_model_torch_reference)
  target_compile_definitions(motion_net_bench PRIVATE SAMP_WITH_TORCH=1)
endif()

# Characters sustained at 30 fps and frame latency, over real gRPC streams to
# an in-process server (docs/performance.md, "Motion runtime (issue 7)").
add_executable(samp-load-bench load_bench.cc)
target_link_libraries(samp-load-bench PRIVATE
  samp::server samp::client_security samp::proto samp::model samp::furniture samp::cli_scene samp::client
  gRPC::grpc++ absl::flags absl::flags_parse absl::flags_usage absl::strings absl::str_format)
