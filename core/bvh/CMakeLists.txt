# BVH files: parser, writer, evaluation (generic over skeletons); retargeting
# onto our 22 joints and export of our skeleton's motion and of clips.
add_library(samp_bvh bvh.cc bvh_parse.cc retarget.cc export.cc)
add_library(samp::bvh ALIAS samp_bvh)
target_link_libraries(samp_bvh
  PUBLIC samp::skeleton samp::clip samp::geometry samp::base)
