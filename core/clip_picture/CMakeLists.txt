# samp::clip_picture: an SVG picture of a clip (top-down path + stick figures).
add_library(samp_clip_picture clip_picture.cc)
add_library(samp::clip_picture ALIAS samp_clip_picture)
target_link_libraries(samp_clip_picture
  PUBLIC samp::skeleton samp::geometry samp::base)
