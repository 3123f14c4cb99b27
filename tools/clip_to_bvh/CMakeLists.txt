# samp-clip-to-bvh: a clip file (docs/clip-format.md) -> BVH for Blender.
add_executable(samp-clip-to-bvh main.cc)
target_link_libraries(samp-clip-to-bvh
  PRIVATE samp::bvh samp::clip
  PRIVATE absl::flags absl::flags_parse absl::flags_usage)
