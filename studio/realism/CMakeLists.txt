# samp::studio_realism: how close motion is to real people's (issue 17):
# keypoints of any BVH layout or clip, gait events and statistics, sitting
# down and standing up, the report against the real ranges, and its picture
# (cairo, private: no cairo header in plot.h).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
add_library(samp_studio_realism
  keypoints.cc gait.cc transitions.cc realism.cc plot.cc realism_command.cc)
add_library(samp::studio_realism ALIAS samp_studio_realism)
target_link_libraries(samp_studio_realism
  PUBLIC samp::bvh samp::clip samp::skeleton samp::geometry
  PUBLIC absl::status absl::statusor
  PRIVATE PkgConfig::CAIRO absl::strings absl::str_format)
