# The `samp` command-line tool. Argument parsing and printing live in a small
# library so that tests/client can test them without a server.
add_library(samp_cli_lib STATIC args.cc print.cc)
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

add_executable(samp samp_main.cc demo.cc)
target_link_libraries(samp
  PRIVATE samp_cli_lib
  PRIVATE samp_cli_scene)
# Installed next to lib/: find libsamp_client.so relative to the binary.
set_target_properties(samp PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS samp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
