# samp::studio_checks: quality checks over recorded clips.
add_library(samp_studio_checks checks.cc)
add_library(samp::studio_checks ALIAS samp_studio_checks)
target_link_libraries(samp_studio_checks
  PUBLIC samp::clip samp::skeleton
  PRIVATE absl::strings)

# samp::studio_locomotion: seeded styles, procedural locomotion and labels.
add_library(samp_studio_locomotion
  style.cc labels.cc root_motion.cc footsteps.cc synthesize.cc augment.cc)
add_library(samp::studio_locomotion ALIAS samp_studio_locomotion)
target_link_libraries(samp_studio_locomotion
  PUBLIC samp::clip samp::skeleton samp::geometry
  PRIVATE absl::strings)

# --- samp::studio_scenarios (owned by the scenarios/record work) ---
# samp::studio_scenarios: the named recording scenarios (kRoom plans its
# routes in the demo room, hence furniture, scene and nav).
add_library(samp_studio_scenarios scenarios.cc)
add_library(samp::studio_scenarios ALIAS samp_studio_scenarios)
target_link_libraries(samp_studio_scenarios
  PUBLIC samp::studio_locomotion
  PRIVATE samp::furniture samp::scene samp::nav
  PRIVATE absl::strings)

# samp-studio: the studio's command line (check, record, furniture).
add_executable(samp-studio studio_main.cc)
target_link_libraries(samp-studio
  PRIVATE samp::studio_checks samp::studio_scenarios samp::studio_locomotion samp::clip
  PRIVATE samp::clip_picture samp::bvh
  PRIVATE samp::furniture samp::scene
  PRIVATE absl::strings absl::str_format)

# --- samp::studio_rooms (owned by the rooms/penetration work) ---
# samp::studio_rooms: procedurally furnished rooms (furniture library,
# scene, navmesh) and body-versus-scene penetration of clips.
add_library(samp_studio_rooms rooms.cc penetration.cc room_file.cc)
add_library(samp::studio_rooms ALIAS samp_studio_rooms)
target_link_libraries(samp_studio_rooms
  PUBLIC samp::studio_locomotion samp::furniture samp::scene samp::nav samp::clip samp::skeleton
  PRIVATE samp::studio_parametric absl::strings)

# samp::studio_generate: the MotionNet and GoalNet datasets from clips in
# generated rooms (`samp-studio generate`).
add_library(samp_studio_generate generate.cc generate_command.cc report_print.cc contact_sheet.cc)
add_library(samp::studio_generate ALIAS samp_studio_generate)
target_link_libraries(samp_studio_generate
  PUBLIC samp::studio_rooms samp::studio_checks samp::studio_locomotion samp::furniture
  PRIVATE samp::model samp::scene samp::nav samp::clip samp::studio_parametric samp::studio_picture
  PRIVATE Threads::Threads
  PRIVATE absl::strings absl::str_format)
target_link_libraries(samp-studio PRIVATE samp::studio_generate)

add_subdirectory(picture)
add_subdirectory(parametric)

# samp::studio_realism: `samp-studio realism`, motion against real capture
# (issue 17; studio/realism/).
add_subdirectory(realism)
target_link_libraries(samp-studio PRIVATE samp::studio_realism)
