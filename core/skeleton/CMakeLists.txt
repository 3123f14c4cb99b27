# samp::skeleton: the 22-joint body, kinematics, IK and joint limits.
add_library(samp_skeleton skeleton.cc)
add_library(samp::skeleton ALIAS samp_skeleton)
target_link_libraries(samp_skeleton
  PUBLIC samp::geometry samp::base)
