# Tests for core/skeleton.
samp_add_test(skeleton_test
  SOURCES skeleton_test.cc
  LIBS samp::skeleton)
samp_add_test(skeleton_ik_limits_test
  SOURCES ik_limits_test.cc
  LIBS samp::skeleton)
