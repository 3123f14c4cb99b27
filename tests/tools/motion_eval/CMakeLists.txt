# Tests for tools/motion_eval: samp-motion-eval's measures and starts on
# hand-made frames in a small room built by the test.
samp_add_test(motion_eval_metrics_test
  SOURCES metrics_test.cc
  LIBS samp::motion_eval samp::motion samp::nav samp::scene samp::skeleton samp::clip)

# The room files of rooms/ (skipped without Debian's CC0 furniture library).
samp_add_test(motion_eval_rooms_test
  SOURCES rooms_test.cc
  LIBS samp::motion_eval samp::studio_rooms samp::furniture samp::motion samp::nav samp::scene)
target_compile_definitions(motion_eval_rooms_test PRIVATE SAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The training data's pelvis heights (tools/motion_eval/pelvis_reference.h).
samp_add_test(motion_eval_pelvis_reference_test
  SOURCES pelvis_reference_test.cc
  LIBS samp::motion_eval samp::clip samp::skeleton)
