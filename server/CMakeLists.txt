# server/: the gRPC service (samp::server), the samp-server executable and the
# samp-healthcheck probe.
find_package(OpenSSL REQUIRED)

# grpc.health.v1 client code for the probe (our own copy of the public spec:
# Debian ships none). Registered with protobuf as "server/grpc_health_v1.proto".
set(SAMP_HEALTH_PROTO "${CMAKE_CURRENT_SOURCE_DIR}/grpc_health_v1.proto")
set(SAMP_HEALTH_OUT "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${SAMP_HEALTH_OUT}/server")
set(SAMP_HEALTH_SRCS
  "${SAMP_HEALTH_OUT}/server/grpc_health_v1.pb.cc"
  "${SAMP_HEALTH_OUT}/server/grpc_health_v1.grpc.pb.cc")
add_custom_command(
  OUTPUT ${SAMP_HEALTH_SRCS}
    "${SAMP_HEALTH_OUT}/server/grpc_health_v1.pb.h"
    "${SAMP_HEALTH_OUT}/server/grpc_health_v1.grpc.pb.h"
  COMMAND protobuf::protoc
    --proto_path=${PROJECT_SOURCE_DIR}
    --cpp_out=${SAMP_HEALTH_OUT}
    --grpc_out=${SAMP_HEALTH_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${SAMP_HEALTH_PROTO}
  DEPENDS ${SAMP_HEALTH_PROTO}
  COMMENT "Generating C++ from server/grpc_health_v1.proto")

# What our own raw gRPC clients (probe, load bench, tests) need for TLS and
# tenants' tokens.
add_library(samp_client_security STATIC client_security.cc)
add_library(samp::client_security ALIAS samp_client_security)
target_link_libraries(samp_client_security
  PUBLIC samp::base
  PUBLIC gRPC::grpc++)

# The health probe: CheckHealth() for samp-healthcheck and the tests.
add_library(samp_health_probe STATIC health_probe.cc ${SAMP_HEALTH_SRCS})
add_library(samp::health_probe ALIAS samp_health_probe)
target_include_directories(samp_health_probe PUBLIC "${SAMP_HEALTH_OUT}")
target_link_libraries(samp_health_probe
  PUBLIC samp::base
  PUBLIC samp::client_security
  PUBLIC protobuf::libprotobuf
  PUBLIC gRPC::grpc++)

add_executable(samp-healthcheck healthcheck_main.cc)
target_link_libraries(samp-healthcheck
  PRIVATE samp::health_probe
  PRIVATE absl::flags absl::flags_parse absl::flags_usage)

add_library(samp_server_lib STATIC
  config.cc
  convert.cc
  deferred_call.cc
  frame_scheduler.cc
  malformed_request.cc
  models.cc
  motion_service.cc
  scene_store.cc
  server.cc
  session_store.cc
  tenants.cc
  worker_pool.cc)
add_library(samp::server ALIAS samp_server_lib)
# The shipped weights (models/): ServerConfig's default paths. The Docker
# image installs them elsewhere and passes --models_dir.
target_compile_definitions(samp_server_lib
  PRIVATE SAMP_DEFAULT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(samp_server_lib
  PUBLIC samp::base
  PUBLIC absl::status absl::statusor absl::synchronization absl::time
  PRIVATE absl::flat_hash_map absl::strings absl::str_format
  PRIVATE samp::proto
  # The service's internal headers (scene and session stores, the scheduler)
  # hold core types; the tests include them.
  PUBLIC samp::scene
  PUBLIC samp::nav
  PUBLIC samp::model
  PRIVATE gRPC::grpc++
  PRIVATE gRPC::grpc++_reflection
  PRIVATE OpenSSL::Crypto)
# core/motion is being written alongside; until its target exists the
# library compiles against its headers only.
if(TARGET samp::motion)
  target_link_libraries(samp_server_lib PUBLIC samp::motion)
endif()

add_executable(samp-server main.cc)
target_link_libraries(samp-server
  PRIVATE samp::server
  PRIVATE absl::flags absl::flags_parse absl::flags_usage)

install(TARGETS samp-server samp-healthcheck RUNTIME DESTINATION bin)
