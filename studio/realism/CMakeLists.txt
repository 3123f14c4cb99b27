# samp::studio_realism: how close motion is to real people's (issue 17):
# keypoints of any BVH layout or clip, gait events and statistics, sitting
# down and standing up, the report against the real ranges, and its picture
# (core/png, private: no cairo header in plot.h).
add_library(samp_studio_realism
  keypoints.cc gait.cc transitions.cc realism.cc plot.cc realism_command.cc)
add_library(samp::studio_realism ALIAS samp_studio_realism)
target_link_libraries(samp_studio_realism
  PUBLIC samp::bvh samp::clip samp::skeleton samp::geometry
  PUBLIC absl::status absl::statusor
  PRIVATE samp::png_canvas absl::strings absl::str_format)
