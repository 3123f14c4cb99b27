#include "samp/client/client.h"

#include <algorithm>
#include <chrono>
#include <climits>

#include "convert.h"
#include "grpcpp/grpcpp.h"
#include "samp/v1/samp.grpc.pb.h"

namespace samp::client {

struct Client::Impl {
  // Both the channel and the stub are thread-safe; each call gets its own
  // ClientContext, which is what makes Client usable from several threads.
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::MotionService::Stub> stub;
  ClientOptions options;

  void SetDeadline(grpc::ClientContext* context) const {
    // An infinite timeout would let a dead server hang the caller, and a
    // NaN one would convert to garbage: clamp to [1 ms, 1 day] (NaN -> 1 ms).
    double seconds = options.timeout_seconds;
    if (!(seconds >= 1e-3)) seconds = 1e-3;
    seconds = std::min(seconds, 86400.0);
    const auto timeout = std::chrono::duration_cast<std::chrono::system_clock::duration>(
        std::chrono::duration<double>(seconds));
    context->set_deadline(std::chrono::system_clock::now() + timeout);
  }
};

std::unique_ptr<Client> Client::Connect(const std::string& address, const ClientOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  grpc::ChannelArguments args;
  const int max_bytes =
      static_cast<int>(std::min<size_t>(options.max_message_bytes, static_cast<size_t>(INT_MAX)));
  args.SetMaxSendMessageSize(max_bytes);
  args.SetMaxReceiveMessageSize(max_bytes);
  impl->channel = grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
  impl->stub = v1::MotionService::NewStub(impl->channel);
  return std::unique_ptr<Client>(new Client(std::move(impl)));
}

Client::Client(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Client::~Client() = default;

Result<SceneInfo> Client::SetScene(const SceneSpec& scene) {
  v1::SetSceneRequest request;
  internal::ToProto(scene, &request);
  v1::SetSceneResponse response;
  grpc::ClientContext context;
  impl_->SetDeadline(&context);
  const grpc::Status status = impl_->stub->SetScene(&context, request, &response);
  if (!status.ok()) return internal::FromStatus(status);
  return internal::FromProto(response);
}

Result<Path> Client::PlanPath(const std::string& scene_id, const Vec3& start, const Vec3& goal,
                              const Agent& agent) {
  v1::PlanPathRequest request;
  internal::ToProto(scene_id, start, goal, agent, &request);
  v1::PlanPathResponse response;
  grpc::ClientContext context;
  impl_->SetDeadline(&context);
  const grpc::Status status = impl_->stub->PlanPath(&context, request, &response);
  if (!status.ok()) return internal::FromStatus(status);
  return internal::FromProto(response);
}

const char* ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk:
      return "OK";
    case ErrorCode::kCancelled:
      return "CANCELLED";
    case ErrorCode::kUnknown:
      return "UNKNOWN";
    case ErrorCode::kInvalidArgument:
      return "INVALID_ARGUMENT";
    case ErrorCode::kDeadlineExceeded:
      return "DEADLINE_EXCEEDED";
    case ErrorCode::kNotFound:
      return "NOT_FOUND";
    case ErrorCode::kAlreadyExists:
      return "ALREADY_EXISTS";
    case ErrorCode::kPermissionDenied:
      return "PERMISSION_DENIED";
    case ErrorCode::kResourceExhausted:
      return "RESOURCE_EXHAUSTED";
    case ErrorCode::kFailedPrecondition:
      return "FAILED_PRECONDITION";
    case ErrorCode::kAborted:
      return "ABORTED";
    case ErrorCode::kOutOfRange:
      return "OUT_OF_RANGE";
    case ErrorCode::kUnimplemented:
      return "UNIMPLEMENTED";
    case ErrorCode::kInternal:
      return "INTERNAL";
    case ErrorCode::kUnavailable:
      return "UNAVAILABLE";
    case ErrorCode::kDataLoss:
      return "DATA_LOSS";
    case ErrorCode::kUnauthenticated:
      return "UNAUTHENTICATED";
  }
  return "UNKNOWN";
}

const char* Version() { return SAMP_CLIENT_VERSION; }

}  // namespace samp::client
