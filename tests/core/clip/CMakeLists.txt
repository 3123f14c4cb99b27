# Tests for core/clip.
samp_add_test(clip_test
  SOURCES clip_test.cc
  LIBS samp::clip)
