# Tests for core/motion. Those on the demo room skip when Debian's CC0
# furniture library (sweethome3d-furniture) is not installed.
add_library(samp_motion_demo_world STATIC demo_world.cc)
target_link_libraries(samp_motion_demo_world
  PUBLIC samp::motion
  PUBLIC GTest::gtest
  PRIVATE samp::furniture)
target_compile_definitions(samp_motion_demo_world PRIVATE SAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

samp_add_test(motion_world_test
  SOURCES world_test.cc
  LIBS samp::motion)

samp_add_test(motion_character_test
  SOURCES character_test.cc
  LIBS samp::motion samp_motion_demo_world)

samp_add_test(motion_goals_test
  SOURCES goals_test.cc
  LIBS samp::motion samp::furniture samp_motion_demo_world)

samp_add_test(motion_foot_contact_test
  SOURCES foot_contact_test.cc
  LIBS samp::motion)
