# BVH files: parser, writer, evaluation (generic); CMU retargeting and export
# of our skeleton once core/skeleton exists.
add_library(samp_bvh bvh.cc bvh_parse.cc)
add_library(samp::bvh ALIAS samp_bvh)
target_link_libraries(samp_bvh
  PUBLIC samp::geometry samp::base)
