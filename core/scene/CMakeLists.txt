# samp::scene: mesh import and repair, the occupancy field, interaction grids
# and distance queries. CGAL is confined to mesh_io_cgal.cc and
# scene_cgal.cc (each CGAL translation unit costs ~1 GB and 15-30 s).
add_library(samp_scene
  gltf_reader.cc
  interaction_grid.cc
  mesh.cc
  mesh_import.cc
  mesh_io_cgal.cc
  mesh_repair.cc
  obj_reader.cc
  object_category.cc
  object_frame.cc
  occupancy.cc
  off_reader.cc
  ply_reader.cc
  scene.cc
  scene_cgal.cc
)
add_library(samp::scene ALIAS samp_scene)
target_link_libraries(samp_scene
  PUBLIC samp::geometry
  PUBLIC samp::base
  PUBLIC absl::span
  PUBLIC absl::status
  PUBLIC absl::statusor
  PRIVATE absl::flat_hash_map
  PRIVATE absl::flat_hash_set
  PRIVATE absl::str_format
  PRIVATE CGAL::CGAL
  PRIVATE TinyGLTF::TinyGLTF)
