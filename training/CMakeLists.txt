# training/: libtorch trainers for the method's networks (issue 6,
# docs/training.md). Built only where libtorch is installed (the top
# CMakeLists adds this directory under if(Torch_FOUND)); torch's headers stay
# in the trainers' .cc files.
# goal_eval.cc uses only the engine (no torch), so it measures what the
# service runs.
add_library(samp_training STATIC
  goal_trainer.cc
  goal_eval.cc
  motion_eval.cc
  rollout_feedback.cc
  torch_support.cc
  motion_trainer.cc)
add_library(samp::training ALIAS samp_training)
target_link_libraries(samp_training
  PUBLIC samp::model
  PUBLIC absl::status
  PUBLIC absl::statusor
  PRIVATE ${TORCH_LIBRARIES}
  PRIVATE ${CMAKE_DL_LIBS}
  PRIVATE absl::strings
  PRIVATE absl::str_format)

# Config files (JSON) and the loss plot (core/png): no torch in either.
target_sources(samp_training PRIVATE train_config.cc loss_plot.cc)
target_link_libraries(samp_training
  PRIVATE nlohmann_json::nlohmann_json
  PRIVATE samp::png_canvas)

# samp-train: the trainers' command line.
add_executable(samp-train train_main.cc)
target_link_libraries(samp-train PRIVATE samp::training absl::strings absl::str_format)
