# samp-clip-picture: BVH (CMU cgspeed or our own export) -> SVG picture.
add_executable(samp-clip-picture main.cc)
target_link_libraries(samp-clip-picture
  PRIVATE samp::clip_picture samp::bvh samp::clip samp::skeleton
  PRIVATE absl::flags absl::flags_parse absl::flags_usage)
