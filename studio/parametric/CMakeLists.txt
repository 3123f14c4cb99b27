# samp::studio_parametric: seats drawn from a seed, with exact goals
# (docs/furniture.md, "Parametric furniture").
add_library(samp_studio_parametric furniture.cc)
add_library(samp::studio_parametric ALIAS samp_studio_parametric)
target_link_libraries(samp_studio_parametric
  PUBLIC samp::furniture samp::scene samp::geometry
  PUBLIC absl::status absl::statusor
  PRIVATE samp::base absl::strings)
