# Tests for server/: units (config, worker pool, scene store, conversion) and
# the service through a real in-process server on a loopback port.
find_package(OpenSSL REQUIRED)  # the scene id test hashes independently
add_library(samp_server_test_support STATIC test_scenes.cc server_fixture.cc demo_room.cc)
target_link_libraries(samp_server_test_support
  PUBLIC samp::server samp::proto gRPC::grpc++ GTest::gtest GTest::gmock absl::strings
  PUBLIC samp::furniture samp::scene samp::model)

samp_add_test(server_config_test SOURCES config_test.cc LIBS samp::server)
samp_add_test(server_tenants_test SOURCES tenants_test.cc LIBS samp::server)
samp_add_test(server_worker_pool_test SOURCES worker_pool_test.cc
  LIBS samp::server absl::synchronization)
samp_add_test(server_scene_store_test SOURCES scene_store_test.cc
  LIBS samp_server_test_support samp::scene samp::nav OpenSSL::Crypto)
samp_add_test(server_convert_test SOURCES convert_test.cc
  LIBS samp_server_test_support samp::scene samp::nav)
samp_add_test(server_motion_service_test SOURCES motion_service_test.cc
  LIBS samp_server_test_support)
samp_add_test(server_lifecycle_test SOURCES server_test.cc
  LIBS samp_server_test_support samp::health_probe)

# Sessions and streaming (docs/sessions.md).
samp_add_test(server_session_store_test SOURCES session_store_test.cc
  LIBS samp::server samp::proto)
samp_add_test(server_sessions_test SOURCES sessions_test.cc LIBS samp_server_test_support)
samp_add_test(server_streaming_test SOURCES streaming_test.cc LIBS samp_server_test_support)
samp_add_test(server_motion_acceptance_test SOURCES motion_acceptance_test.cc
  LIBS samp_server_test_support samp::studio_rooms samp::clip)
