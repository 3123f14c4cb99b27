# samp::clip: labelled motion clips and their file format (docs/clip-format.md).
add_library(samp_clip clip.cc)
add_library(samp::clip ALIAS samp_clip)
target_link_libraries(samp_clip
  PUBLIC samp::skeleton)
