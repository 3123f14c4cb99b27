# Hostile clients replayed against a real server (docs/reliability.md):
# bounded, a few seconds each.
add_library(samp_raw_http2 STATIC raw_http2.cc)
target_link_libraries(samp_raw_http2 PUBLIC samp::base)

samp_add_test(reliability_hostile_clients_test SOURCES hostile_clients_test.cc
  LIBS samp_server_test_support samp_raw_http2)
samp_add_test(reliability_upload_memory_test SOURCES upload_memory_test.cc LIBS samp::scene)
# Peak memory of the worst SetScene the limits allow (children, about 30 s).
samp_add_test(reliability_scene_memory_test SOURCES scene_memory_test.cc
  LIBS samp_server_test_support)
# Resident memory over many scenes and sessions (about 15 s).
samp_add_test(reliability_soak_test SOURCES soak_test.cc LIBS samp_server_test_support)

# TLS and tenants (docs/reliability.md, "Tenants and TLS"): certificates are
# made by scripts/make-test-certs.sh for each run (openssl).
samp_add_test(reliability_tenants_tls_test
  SOURCES tenants_tls_test.cc ${PROJECT_SOURCE_DIR}/tests/client/test_room.cc
  LIBS samp_server_test_support samp::client samp_cli_lib samp::health_probe
    samp::client_security gRPC::grpc++)
target_compile_definitions(reliability_tenants_tls_test
  PRIVATE SAMP_MAKE_TEST_CERTS="${PROJECT_SOURCE_DIR}/scripts/make-test-certs.sh"
  PRIVATE SAMP_HEALTHCHECK="$<TARGET_FILE:samp-healthcheck>")
add_dependencies(reliability_tenants_tls_test samp-healthcheck)
