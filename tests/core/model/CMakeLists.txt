# Tests for core/model.
add_library(samp_model_test_clips STATIC test_clips.cc)
target_link_libraries(samp_model_test_clips
  PUBLIC samp::clip samp::skeleton)

samp_add_test(model_feature_layout_test
  SOURCES feature_layout_test.cc
  LIBS samp::model samp::scene)

samp_add_test(model_motion_state_test
  SOURCES motion_state_test.cc
  LIBS samp::model samp_model_test_clips)

samp_add_test(model_dataset_test
  SOURCES dataset_test.cc
  LIBS samp::model samp_model_test_clips)
