# Tests for training/ (added only where libtorch is installed): the GoalNet
# trainer and the samp-train command.
samp_add_test(training_goal_trainer_test
  SOURCES goal_trainer_test.cc
  LIBS samp::training samp::model)
add_dependencies(training_goal_trainer_test samp-train)
target_compile_definitions(training_goal_trainer_test
  PRIVATE SAMP_TRAIN_BINARY="$<TARGET_FILE:samp-train>")

# The GoalNet evaluation (engine only) and `samp-train evaluate-goalnet`.
samp_add_test(training_goal_eval_test
  SOURCES goal_eval_test.cc
  LIBS samp::training samp::model)
add_dependencies(training_goal_eval_test samp-train)
target_compile_definitions(training_goal_eval_test
  PRIVATE SAMP_TRAIN_BINARY="$<TARGET_FILE:samp-train>")

# The MotionNet evaluation (engine only) and `samp-train evaluate-motionnet`.
samp_add_test(training_motion_eval_test
  SOURCES motion_eval_test.cc
  LIBS samp::training samp::model samp_model_test_clips)
add_dependencies(training_motion_eval_test samp-train)
target_compile_definitions(training_motion_eval_test
  PRIVATE SAMP_TRAIN_BINARY="$<TARGET_FILE:samp-train>")
