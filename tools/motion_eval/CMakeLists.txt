# samp-motion-eval: the motion controller's acceptance figures on the demo
# room (docs/quality.md, "The motion controller on the demo room").
add_executable(samp-motion-eval main.cc)
target_link_libraries(samp-motion-eval
  PRIVATE samp::motion samp::furniture samp::studio_rooms samp::scene samp::skeleton samp::clip
  PRIVATE absl::flags absl::flags_parse absl::flags_usage absl::strings)
