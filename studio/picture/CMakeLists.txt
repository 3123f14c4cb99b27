# samp::studio_picture: sheets of 3D views (meshes, goals, stick figures)
# written as PNG (core/png; cairo stays out of the header).
add_library(samp_studio_picture picture_sheet.cc)
add_library(samp::studio_picture ALIAS samp_studio_picture)
target_link_libraries(samp_studio_picture
  PUBLIC samp::scene samp::geometry absl::status absl::statusor
  PRIVATE samp::png_canvas absl::strings)
