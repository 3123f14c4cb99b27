// Answers a request that does not parse (truncated, a bad varint, a wrong
// wire type, invalid UTF-8 in a string field) with INVALID_ARGUMENT naming
// the message type, as samp.proto promises. gRPC 1.51's callback handlers
// answer it with UNIMPLEMENTED and no message (server_callback_handlers.h:
// a failed Deserialize leaves no request, and the call is failed as if the
// method did not exist). A server interceptor sees the missing request when
// the message arrives (POST_RECV_MESSAGE) and rewrites that status before
// it is sent (PRE_SEND_STATUS); every other call passes through untouched.
#ifndef SAMP_SERVER_MALFORMED_REQUEST_H_
#define SAMP_SERVER_MALFORMED_REQUEST_H_

#include <memory>

#include "grpcpp/support/server_interceptor.h"

namespace samp::server {

// Interceptors for the methods of samp.v1.MotionService (its request types
// come from the service's protobuf descriptor); none for other services.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>
MalformedRequestInterceptors();

}  // namespace samp::server

#endif  // SAMP_SERVER_MALFORMED_REQUEST_H_
