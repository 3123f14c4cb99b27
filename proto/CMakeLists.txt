# The wire contract: generated C++ for samp/v1/samp.proto (messages + gRPC).
set(SAMP_PROTO_FILE "${CMAKE_CURRENT_SOURCE_DIR}/samp/v1/samp.proto")
set(SAMP_PROTO_OUT "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${SAMP_PROTO_OUT}/samp/v1")
set(SAMP_PROTO_SRCS "${SAMP_PROTO_OUT}/samp/v1/samp.pb.cc" "${SAMP_PROTO_OUT}/samp/v1/samp.grpc.pb.cc")
set(SAMP_PROTO_HDRS "${SAMP_PROTO_OUT}/samp/v1/samp.pb.h" "${SAMP_PROTO_OUT}/samp/v1/samp.grpc.pb.h")
add_custom_command(
  OUTPUT ${SAMP_PROTO_SRCS} ${SAMP_PROTO_HDRS}
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --cpp_out=${SAMP_PROTO_OUT}
    --grpc_out=${SAMP_PROTO_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${SAMP_PROTO_FILE}
  DEPENDS ${SAMP_PROTO_FILE}
  COMMENT "Generating C++ from samp/v1/samp.proto")

add_library(samp_proto STATIC ${SAMP_PROTO_SRCS})
add_library(samp::proto ALIAS samp_proto)
target_include_directories(samp_proto PUBLIC "${SAMP_PROTO_OUT}")
target_link_libraries(samp_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# Generated code is not ours to warn about.
target_compile_options(samp_proto PRIVATE -w)
