# Tests for studio/: the quality checks and the samp-studio command.
add_library(samp_studio_synthetic_clips STATIC synthetic_clips.cc)
target_link_libraries(samp_studio_synthetic_clips
  PUBLIC samp::clip samp::skeleton)

samp_add_test(studio_checks_test
  SOURCES checks_test.cc
  LIBS samp::studio_checks samp_studio_synthetic_clips)

samp_add_test(studio_command_test
  SOURCES studio_command_test.cc
  LIBS samp_studio_synthetic_clips)
add_dependencies(studio_command_test samp-studio)
target_compile_definitions(studio_command_test
  PRIVATE SAMP_STUDIO_BINARY="$<TARGET_FILE:samp-studio>")

samp_add_test(studio_scenarios_test
  SOURCES scenarios_test.cc
  LIBS samp::studio_scenarios samp::furniture samp::scene samp::nav)

samp_add_test(studio_record_command_test
  SOURCES record_command_test.cc
  LIBS samp::studio_scenarios samp::studio_locomotion samp::clip samp::bvh samp::furniture)
add_dependencies(studio_record_command_test samp-studio)
target_compile_definitions(studio_record_command_test
  PRIVATE SAMP_STUDIO_BINARY="$<TARGET_FILE:samp-studio>")

samp_add_test(studio_locomotion_test
  SOURCES locomotion_test.cc
  LIBS samp::studio_locomotion samp::studio_checks)

# --- rooms and penetration (owned by the rooms/penetration work) ---
samp_add_test(studio_rooms_test
  SOURCES rooms_test.cc
  LIBS samp::studio_rooms samp::furniture samp::scene samp::nav absl::strings)

samp_add_test(studio_penetration_test
  SOURCES penetration_test.cc
  LIBS samp::studio_rooms samp::scene samp::skeleton samp::clip)

samp_add_test(studio_generate_test
  SOURCES generate_test.cc
  LIBS samp::studio_generate samp::studio_parametric samp::model samp::furniture)

samp_add_test(studio_room_file_test
  SOURCES room_file_test.cc
  LIBS samp::studio_rooms samp::studio_generate samp::studio_locomotion samp::furniture)
add_dependencies(studio_room_file_test samp-studio)
target_compile_definitions(studio_room_file_test
  PRIVATE SAMP_STUDIO_BINARY="$<TARGET_FILE:samp-studio>")

# studio/realism; the real clips are read from shared/mocap beside the
# checkout (skipped where it is absent; never copied into the repository).
samp_add_test(studio_realism_test
  SOURCES realism_test.cc
  LIBS samp::studio_realism samp_studio_synthetic_clips samp::bvh samp::skeleton)
target_compile_definitions(studio_realism_test
  PRIVATE SAMP_MOCAP_DIR="${PROJECT_SOURCE_DIR}/../shared/mocap")

# The studio's own walk and run, measured by studio/realism.
samp_add_test(studio_gait_realism_test
  SOURCES gait_realism_test.cc
  LIBS samp::studio_realism samp::studio_scenarios samp::studio_locomotion)

# Parametric pieces: valid meshes, exact goals the library's check and
# search agree with.
samp_add_test(studio_parametric_furniture_test
  SOURCES parametric_furniture_test.cc
  LIBS samp::studio_parametric samp::furniture samp::scene)

# Parametric pieces as library items: ids, items, held-out regions.
samp_add_test(studio_parametric_library_test
  SOURCES parametric_library_test.cc
  LIBS samp::studio_parametric samp::furniture)

# Picture sheets: meshes drawn where the view puts them, as PNG.
samp_add_test(studio_picture_sheet_test
  SOURCES picture_sheet_test.cc
  LIBS samp::studio_picture PkgConfig::CAIRO)

# The dataset's contact sheet: which frame, which furniture, the PNG.
samp_add_test(studio_contact_sheet_test
  SOURCES contact_sheet_test.cc
  LIBS samp::studio_generate samp::clip samp::scene)
