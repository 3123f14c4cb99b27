# samp::nav: Recast navmesh build and Detour path queries.
add_library(samp_nav navmesh.cc navmesh_build.cc surface_layers.cc corridor_search.cc nav_input.cc)
add_library(samp::nav ALIAS samp_nav)
target_link_libraries(samp_nav
  PUBLIC samp::scene
  PUBLIC samp::geometry
  PUBLIC samp::base
  PRIVATE samp_recast)
