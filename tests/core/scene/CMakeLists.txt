# Tests for core/scene.
samp_add_test(scene_mesh_import_test
  SOURCES mesh_import_test.cc
  LIBS samp::scene)
# Real-world OBJ files: the CC0 furniture library (a zip), unpacked once here.
set(SAMP_CC0_LIBRARY "/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f")
set(SAMP_CC0_UNPACKED "${CMAKE_CURRENT_BINARY_DIR}/cc0")
if(EXISTS "${SAMP_CC0_LIBRARY}" AND NOT EXISTS "${SAMP_CC0_UNPACKED}/blendswap-cc-0")
  file(ARCHIVE_EXTRACT INPUT "${SAMP_CC0_LIBRARY}" DESTINATION "${SAMP_CC0_UNPACKED}")
endif()
target_compile_definitions(scene_mesh_import_test PRIVATE
  SAMP_CC0_MODELS_DIR="${SAMP_CC0_UNPACKED}/blendswap-cc-0")
samp_add_test(scene_mesh_repair_test
  SOURCES mesh_repair_test.cc
  LIBS samp::scene)
samp_add_test(scene_occupancy_test
  SOURCES occupancy_test.cc
  LIBS samp::scene)
samp_add_test(scene_interaction_grid_test
  SOURCES interaction_grid_test.cc
  LIBS samp::scene samp::model)
samp_add_test(scene_test
  SOURCES scene_test.cc
  LIBS samp::scene)
samp_add_test(scene_object_frame_test
  SOURCES object_frame_test.cc
  LIBS samp::scene)
