# Tests for core/nav.
add_library(samp_nav_test_support STATIC nav_test_support.cc)
target_link_libraries(samp_nav_test_support PUBLIC samp::nav)
# The grid A* reference is test support, not code under test: optimise it in
# every build so that the debug + sanitizer tests finish in minutes.
target_compile_options(samp_nav_test_support PRIVATE -O2)

samp_add_test(navmesh_test
  SOURCES navmesh_test.cc
  LIBS samp_nav_test_support)
samp_add_test(navmesh_set_test
  SOURCES navmesh_set_test.cc
  LIBS samp_nav_test_support)
samp_add_test(nav_input_test
  SOURCES nav_input_test.cc
  LIBS samp_nav_test_support samp::scene)

# Timings for the report (not a test: nothing is asserted).
add_executable(nav_timing nav_timing.cc)
target_link_libraries(nav_timing PRIVATE samp_nav_test_support samp_recast)
samp_add_test(surface_layers_test
  SOURCES surface_layers_test.cc
  LIBS samp_nav_test_support)
