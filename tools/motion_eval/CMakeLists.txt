# samp-motion-eval: the motion controller's figures on the demo room or any
# room file (docs/quality.md, "The motion controller on the demo room" and
# "Measuring on any room").

# samp::motion_eval: the measures of one episode, the random starts and the
# training data's pelvis heights, on their own so that tests/tools/motion_eval
# can feed them hand-made frames.
add_library(samp_motion_eval metrics.cc starts.cc pelvis_reference.cc)
add_library(samp::motion_eval ALIAS samp_motion_eval)
target_link_libraries(samp_motion_eval
  PUBLIC samp::motion samp::nav samp::scene samp::clip samp::geometry samp::skeleton
  PUBLIC absl::function_ref
  PRIVATE samp::studio_rooms samp::studio_scenarios samp::studio_locomotion samp::base
  PRIVATE absl::strings)

add_executable(samp-motion-eval main.cc top_view.cc)
target_link_libraries(samp-motion-eval
  PRIVATE samp::motion_eval samp::motion samp::furniture samp::studio_rooms samp::scene
  PRIVATE samp::skeleton samp::clip
  # The room picture (--top_view) is the `samp` tool's top view.
  PRIVATE samp_cli_output samp::cli_scene
  PRIVATE absl::flags absl::flags_parse absl::flags_usage absl::strings)
