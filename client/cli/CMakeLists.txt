# The `samp` command-line tool. Argument parsing and printing live in a small
# library so that tests/client can test them without a server.
add_library(samp_cli_lib STATIC args.cc print.cc)
target_link_libraries(samp_cli_lib
  PUBLIC samp::client
  PUBLIC samp::base)

add_executable(samp samp_main.cc demo.cc)
target_link_libraries(samp
  PRIVATE samp_cli_lib
  PRIVATE samp::furniture)
# Installed next to lib/: find libsamp_client.so relative to the binary.
set_target_properties(samp PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS samp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
