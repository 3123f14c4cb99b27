add_library(samp_geometry geometry.cc)
add_library(samp::geometry ALIAS samp_geometry)
target_link_libraries(samp_geometry
  PUBLIC samp::base Eigen3::Eigen)
