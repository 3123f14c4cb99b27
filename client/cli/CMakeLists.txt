# The `samp` command-line tool. Argument parsing, printing and the recording
# of motion streams live in a small library so that tests/client can test
# them without a server.
add_library(samp_cli_lib STATIC args.cc print.cc motion.cc)
target_link_libraries(samp_cli_lib
  PUBLIC samp::client
  PUBLIC samp::base)

# Scenes built with core/furniture, as the client library's SceneSpec (the
# demo and bench/ use it).
add_library(samp_cli_scene STATIC scene_spec.cc)
add_library(samp::cli_scene ALIAS samp_cli_scene)
target_link_libraries(samp_cli_scene
  PUBLIC samp::client
  PUBLIC samp::furniture)

# What the tool writes: streamed motion as BVH (core/bvh) and the top view
# as PNG (core/png, private: no cairo header in top_view.h).
add_library(samp_cli_output STATIC motion_bvh.cc top_view.cc)
target_link_libraries(samp_cli_output
  PUBLIC samp_cli_lib
  PUBLIC samp::bvh
  PRIVATE samp::geometry
  PRIVATE samp::png_canvas)

# The subcommands that run scenarios (`samp step`, `samp demo`), callable
# from tests.
add_library(samp_cli_commands STATIC step.cc demo.cc)
target_link_libraries(samp_cli_commands
  PUBLIC samp_cli_lib
  PUBLIC samp_cli_output
  PUBLIC samp_cli_scene)

add_executable(samp samp_main.cc)
target_link_libraries(samp
  PRIVATE samp_cli_commands)
# Installed next to lib/: find libsamp_client.so relative to the binary.
set_target_properties(samp PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS samp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
