# Tests for core/scene.
samp_add_test(scene_mesh_import_test
  SOURCES mesh_import_test.cc
  LIBS samp::scene)
samp_add_test(scene_mesh_repair_test
  SOURCES mesh_repair_test.cc
  LIBS samp::scene)
samp_add_test(scene_occupancy_test
  SOURCES occupancy_test.cc
  LIBS samp::scene)
samp_add_test(scene_interaction_grid_test
  SOURCES interaction_grid_test.cc
  LIBS samp::scene)
samp_add_test(scene_test
  SOURCES scene_test.cc
  LIBS samp::scene)
