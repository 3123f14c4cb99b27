# Tests for core/bvh.
samp_add_test(bvh_test
  SOURCES bvh_test.cc
  LIBS samp::bvh)
