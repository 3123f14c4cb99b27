# End-to-end: the real samp-server, samp-healthcheck and samp binaries as
# separate processes (see e2e_test.sh).
add_test(NAME e2e.cli_against_server
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/e2e_test.sh"
    "$<TARGET_FILE:samp-server>" "$<TARGET_FILE:samp-healthcheck>" "$<TARGET_FILE:samp>"
    "/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f")
set_tests_properties(e2e.cli_against_server PROPERTIES TIMEOUT 900)
