# Tests for tools/motion_eval: samp-motion-eval's measures and starts on
# hand-made frames in a small room built by the test.
samp_add_test(motion_eval_metrics_test
  SOURCES metrics_test.cc
  LIBS samp::motion_eval samp::motion samp::nav samp::scene samp::skeleton samp::clip)
