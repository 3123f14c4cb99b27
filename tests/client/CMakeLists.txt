# Tests of client/: the CLI's argument parsing, the library against an
# in-process server over a real loopback channel, the library's exported
# symbols, and the installed CMake package used by a separate project.
samp_add_test(samp_cli_args_test SOURCES cli_args_test.cc LIBS samp_cli_lib)
# The BVH and the top view the tool writes, from hand-made streams.
samp_add_test(samp_cli_output_test SOURCES cli_output_test.cc
  LIBS samp_cli_output samp::skeleton PkgConfig::CAIRO)

add_test(NAME client.exports_only_public_api
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh" "$<TARGET_FILE:samp_client>")
set_tests_properties(client.exports_only_public_api PROPERTIES TIMEOUT 60)

# Installs the client component into a temporary prefix and builds
# tests/consumer against it (tests/CMakeLists.txt does not add that folder:
# it is a separate project on purpose).
# Not in sanitizer builds: an instrumented library needs its sanitizer
# runtime loaded first, which a plain consumer program does not do.
if(NOT SAMP_SANITIZE)
  add_test(NAME client.consumer_package
    COMMAND bash "${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer_test.sh"
      "${CMAKE_COMMAND}" "${PROJECT_BINARY_DIR}" "${CMAKE_GENERATOR}" "${PROJECT_VERSION}")
  set_tests_properties(client.consumer_package PROPERTIES TIMEOUT 300)
endif()

# Integration: the library over a real channel to an in-process server.
samp_add_test(samp_client_test SOURCES client_test.cc test_room.cc LIBS samp::client samp::server)

# Sessions and motion streams against an in-process server with the shipped
# models; the demo-room cases skip without the furniture library.
samp_add_test(samp_client_motion_test SOURCES client_motion_test.cc test_room.cc
  LIBS samp::client samp::server samp::cli_scene)

# `samp step` and `samp demo` against an in-process server: their BVH and
# PNG read back. Skipped without the furniture library.
samp_add_test(samp_cli_step_test SOURCES cli_step_test.cc
  LIBS samp_cli_commands samp::server samp::bvh PkgConfig::CAIRO)
