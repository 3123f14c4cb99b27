# samp::model: MotionNet's and GoalNet's feature layout, building X from a
# character's state (shared by the studio, the trainer and the runtime), the
# training datasets' file formats (docs/datasets.md), and the run-time
# MotionNet and GoalNet decoders with their weight files (docs/weights.md).
add_library(samp_model
  dataset.cc
  feature_layout.cc
  goal_net.cc
  latent.cc
  motion_net.cc
  motion_state.cc
  network_tensors.cc
  packed_layer.cc
  task_runner.cc
)
add_library(samp::model ALIAS samp_model)
target_link_libraries(samp_model
  PUBLIC samp::clip
  PUBLIC samp::skeleton
  PUBLIC samp::geometry
  PUBLIC samp::base
  PUBLIC samp::nn
  PUBLIC absl::function_ref
  PUBLIC Threads::Threads
  PUBLIC absl::span
  PUBLIC absl::status
  PUBLIC absl::statusor
  PRIVATE absl::flat_hash_map
  PRIVATE absl::flat_hash_set
  PRIVATE absl::strings
  PRIVATE absl::str_format)
