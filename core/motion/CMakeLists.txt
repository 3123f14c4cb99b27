# samp::motion: the per-character controller of SAMP (method.md, "Run-time
# loop", "Path planning and the task"): the world a scene's characters share
# (floor heights, navmesh, networks), GoalNet's interaction goals, the
# character and the batched stepper.
add_library(samp_motion
  batch.cc
  character.cc
  foot_contact.cc
  goals.cc
  world.cc
)
add_library(samp::motion ALIAS samp_motion)
target_link_libraries(samp_motion
  PUBLIC samp::model
  PUBLIC samp::nav
  PUBLIC samp::scene
  PUBLIC samp::skeleton
  PUBLIC samp::clip
  PUBLIC samp::geometry
  PUBLIC samp::base
  PUBLIC samp::nn
  PUBLIC absl::span
  PUBLIC absl::status
  PUBLIC absl::statusor
  PUBLIC absl::function_ref
  PRIVATE absl::strings
  PRIVATE absl::str_format)
