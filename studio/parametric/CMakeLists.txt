# samp::studio_parametric: seats and beds drawn from a seed, with exact
# goals, and as furniture library items (docs/furniture.md, "Parametric
# furniture").
add_library(samp_studio_parametric furniture.cc library.cc)
add_library(samp::studio_parametric ALIAS samp_studio_parametric)
target_link_libraries(samp_studio_parametric
  PUBLIC samp::furniture samp::scene samp::geometry
  PUBLIC absl::status absl::statusor
  PRIVATE samp::base absl::strings)

# `samp-studio parametric`: the pieces listed and drawn.
add_library(samp_studio_parametric_command parametric_command.cc)
add_library(samp::studio_parametric_command ALIAS samp_studio_parametric_command)
target_link_libraries(samp_studio_parametric_command
  PRIVATE samp::studio_parametric samp::studio_picture absl::strings absl::str_format)
target_link_libraries(samp-studio PRIVATE samp::studio_parametric_command)
