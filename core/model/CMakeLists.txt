# samp::model: MotionNet's and GoalNet's feature layout, building X from a
# character's state (shared by the studio, the trainer and the runtime), and
# the training datasets' file formats (docs/datasets.md).
add_library(samp_model
  dataset.cc
  feature_layout.cc
  motion_state.cc
)
add_library(samp::model ALIAS samp_model)
target_link_libraries(samp_model
  PUBLIC samp::clip
  PUBLIC samp::skeleton
  PUBLIC samp::geometry
  PUBLIC samp::base
  PUBLIC absl::span
  PUBLIC absl::status
  PUBLIC absl::statusor
  PRIVATE absl::flat_hash_map
  PRIVATE absl::flat_hash_set
  PRIVATE absl::strings
  PRIVATE absl::str_format)
