# samp-motion-eval: the motion controller's acceptance figures on the demo
# room (docs/quality.md, "The motion controller on the demo room").

# samp::motion_eval: the measures of one episode and the random starts, on
# their own so that tests/tools/motion_eval can feed them hand-made frames.
add_library(samp_motion_eval metrics.cc starts.cc)
add_library(samp::motion_eval ALIAS samp_motion_eval)
target_link_libraries(samp_motion_eval
  PUBLIC samp::motion samp::nav samp::scene samp::clip samp::geometry
  PRIVATE samp::studio_rooms samp::skeleton samp::base
  PRIVATE absl::strings)

add_executable(samp-motion-eval main.cc)
target_link_libraries(samp-motion-eval
  PRIVATE samp::motion samp::furniture samp::studio_rooms samp::scene samp::skeleton samp::clip
  PRIVATE absl::flags absl::flags_parse absl::flags_usage absl::strings)
