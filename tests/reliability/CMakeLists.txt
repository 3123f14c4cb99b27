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
