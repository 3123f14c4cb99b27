# BVH files: parser, writer, evaluation (generic over skeletons); retargeting
# onto our 22 joints and export of our skeleton's motion.
add_library(samp_bvh bvh.cc bvh_parse.cc)
add_library(samp::bvh ALIAS samp_bvh)
target_link_libraries(samp_bvh
  PUBLIC samp::geometry samp::base)
# core/skeleton is written in parallel; keep configuring while it is absent.
if(TARGET samp_skeleton)
  target_sources(samp_bvh PRIVATE retarget.cc export.cc)
  target_link_libraries(samp_bvh
    PUBLIC samp::skeleton)
endif()
