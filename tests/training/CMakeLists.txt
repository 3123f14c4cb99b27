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

# Config files and the loss plot (no training run).
samp_add_test(training_train_config_test
  SOURCES train_config_test.cc
  LIBS samp::training samp::model nlohmann_json::nlohmann_json)
add_dependencies(training_train_config_test samp-train)
target_compile_definitions(training_train_config_test
  PRIVATE SAMP_TRAIN_BINARY="$<TARGET_FILE:samp-train>"
  PRIVATE SAMP_TRAIN_CONFIGS="${CMAKE_SOURCE_DIR}/training/configs")
samp_add_test(training_loss_plot_test
  SOURCES loss_plot_test.cc
  LIBS samp::training PkgConfig::CAIRO absl::str_format)

# The MotionNet trainer: feedback of scheduled sampling, parity with the
# engine, resume, and a tiny run on the studio's mini dataset.
samp_add_test(training_motion_trainer_test
  SOURCES motion_trainer_test.cc
  LIBS samp::training samp::model samp_model_test_clips)
add_dependencies(training_motion_trainer_test samp-train samp-studio)
target_compile_definitions(training_motion_trainer_test
  PRIVATE SAMP_TRAIN_BINARY="$<TARGET_FILE:samp-train>"
  PRIVATE SAMP_STUDIO_BINARY="$<TARGET_FILE:samp-studio>"
  PRIVATE SAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
