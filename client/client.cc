#include "samp/client/client.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <optional>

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

  // An infinite timeout would let a dead server hang the caller, and a NaN
  // one would convert to garbage: clamp to [1 ms, 1 day] (NaN -> 1 ms).
  double ClampedTimeout() const {
    double seconds = options.timeout_seconds;
    if (!(seconds >= 1e-3)) seconds = 1e-3;
    return std::min(seconds, 86400.0);
  }

  static void SetDeadlineIn(double seconds, grpc::ClientContext* context) {
    const auto timeout = std::chrono::duration_cast<std::chrono::system_clock::duration>(
        std::chrono::duration<double>(seconds));
    context->set_deadline(std::chrono::system_clock::now() + timeout);
  }

  void AddToken(grpc::ClientContext* context) const {
    if (!options.bearer_token.empty()) {
      context->AddMetadata("authorization", "Bearer " + options.bearer_token);
    }
  }

  // A unary call's deadline and token.
  void Prepare(grpc::ClientContext* context) const {
    SetDeadlineIn(ClampedTimeout(), context);
    AddToken(context);
  }

  // A stream's budget in real time on top of the call timeout (see
  // ClientOptions): a real-time stream needs it, and a fast one ends sooner.
  void PrepareStream(uint32_t frame_budget, grpc::ClientContext* context) const {
    SetDeadlineIn(ClampedTimeout() + frame_budget / kFramesPerSecond, context);
    AddToken(context);
  }

  static constexpr double kFramesPerSecond = 30.0;
};

struct FrameStream::Impl {
  // Keeps the channel alive for as long as the call uses it.
  std::shared_ptr<grpc::Channel> channel;
  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::StepFramesResponse>> reader;
  std::atomic<bool> cancelled{false};
  bool read_all = false;  // Read returned false
  std::optional<StreamEnd> end;
  uint32_t frames = 0;
  std::optional<Result<StreamSummary>> result;  // once finished

  // The next event of the stream, or nullopt once Read has returned false.
  // The StreamEnd is kept, not returned; a payload this version does not
  // know is skipped.
  std::optional<StreamEvent> ReadEvent() {
    v1::StepFramesResponse message;
    while (!read_all && reader->Read(&message)) {
      switch (message.payload_case()) {
        case v1::StepFramesResponse::kSkeleton:
          return StreamEvent(internal::FromProto(message.skeleton()));
        case v1::StepFramesResponse::kPlan:
          return StreamEvent(internal::FromProto(message.plan()));
        case v1::StepFramesResponse::kFrame:
          ++frames;
          return StreamEvent(internal::FromProto(message.frame()));
        case v1::StepFramesResponse::kEnd:
          end = internal::FromProto(message.end());
          break;
        case v1::StepFramesResponse::PAYLOAD_NOT_SET:
          break;
      }
    }
    read_all = true;
    return std::nullopt;
  }

  Result<StreamSummary> FinishCall() {
    while (ReadEvent()) {
    }
    const grpc::Status status = reader->Finish();
    StreamSummary summary;
    summary.frames = frames;
    if (end && status.ok()) {
      summary.end = *end;
      return summary;
    }
    // Our own cancel shows up as CANCELLED (or, when the server finished
    // first, as OK without an end we kept reading for): not an error.
    if (cancelled.load() && (status.ok() || status.error_code() == grpc::StatusCode::CANCELLED)) {
      summary.cancelled = true;
      return summary;
    }
    if (!status.ok()) return internal::FromStatus(status);
    return Error{ErrorCode::kInternal, "the server closed the stream without a StreamEnd"};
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
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (options.tls) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = options.tls->root_certificates_pem;
    credentials = grpc::SslCredentials(ssl);
    if (!options.tls->server_name.empty()) {
      args.SetSslTargetNameOverride(options.tls->server_name);
    }
  }
  impl->channel = grpc::CreateCustomChannel(address, credentials, args);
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
  impl_->Prepare(&context);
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
  impl_->Prepare(&context);
  const grpc::Status status = impl_->stub->PlanPath(&context, request, &response);
  if (!status.ok()) return internal::FromStatus(status);
  return internal::FromProto(response);
}

Result<SessionInfo> Client::CreateSession(const std::string& scene_id,
                                          const SessionOptions& options) {
  v1::CreateSessionRequest request;
  internal::ToProto(scene_id, options, &request);
  v1::CreateSessionResponse response;
  grpc::ClientContext context;
  impl_->Prepare(&context);
  const grpc::Status status = impl_->stub->CreateSession(&context, request, &response);
  if (!status.ok()) return internal::FromStatus(status);
  return internal::FromProto(response);
}

Result<std::monostate> Client::CloseSession(const std::string& session_id) {
  v1::CloseSessionRequest request;
  request.set_session_id(session_id);
  v1::CloseSessionResponse response;
  grpc::ClientContext context;
  impl_->Prepare(&context);
  const grpc::Status status = impl_->stub->CloseSession(&context, request, &response);
  if (!status.ok()) return internal::FromStatus(status);
  return std::monostate{};
}

Result<std::vector<Goal>> Client::SampleGoals(const std::string& scene_id,
                                              const std::string& object_id, Action action,
                                              uint32_t count, uint64_t seed) {
  v1::SampleGoalsRequest request;
  internal::ToProto(scene_id, object_id, action, count, seed, &request);
  v1::SampleGoalsResponse response;
  grpc::ClientContext context;
  impl_->Prepare(&context);
  const grpc::Status status = impl_->stub->SampleGoals(&context, request, &response);
  if (!status.ok()) return internal::FromStatus(status);
  return internal::FromProto(response);
}

std::unique_ptr<FrameStream> Client::OpenFrameStream(const std::string& session_id,
                                                     const Command& command, uint32_t frame_budget,
                                                     Pacing pacing) {
  v1::StepFramesRequest request;
  internal::ToProto(session_id, command, frame_budget, pacing, &request);
  auto stream = std::make_unique<FrameStream::Impl>();
  stream->channel = impl_->channel;
  impl_->PrepareStream(frame_budget, &stream->context);
  stream->reader = impl_->stub->StepFrames(&stream->context, request);
  return std::unique_ptr<FrameStream>(new FrameStream(std::move(stream)));
}

Result<StreamSummary> Client::StepFrames(const std::string& session_id, const Command& command,
                                         uint32_t frame_budget, Pacing pacing,
                                         const std::function<bool(const StreamEvent&)>& on_event) {
  const std::unique_ptr<FrameStream> stream =
      OpenFrameStream(session_id, command, frame_budget, pacing);
  while (std::optional<StreamEvent> event = stream->Next()) {
    if (!on_event(*event)) {
      stream->Cancel();
      break;
    }
  }
  return stream->Finish();
}

FrameStream::FrameStream(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

FrameStream::~FrameStream() {
  if (!impl_->result) {
    Cancel();
    impl_->result = impl_->FinishCall();
  }
}

std::optional<StreamEvent> FrameStream::Next() {
  if (impl_->result || impl_->cancelled.load()) return std::nullopt;
  return impl_->ReadEvent();
}

void FrameStream::Cancel() {
  impl_->cancelled.store(true);
  impl_->context.TryCancel();
}

Result<StreamSummary> FrameStream::Finish() {
  if (!impl_->result) impl_->result = impl_->FinishCall();
  return *impl_->result;
}

const char* ActionName(Action action) {
  switch (action) {
    case Action::kIdle:
      return "idle";
    case Action::kWalk:
      return "walk";
    case Action::kRun:
      return "run";
    case Action::kSit:
      return "sit";
    case Action::kLieDown:
      return "lie_down";
  }
  return "unknown";
}

const char* PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kUnspecified:
      return "unspecified";
    case Phase::kIdle:
      return "idle";
    case Phase::kNavigating:
      return "navigating";
    case Phase::kApproaching:
      return "approaching";
    case Phase::kSittingDown:
      return "sitting_down";
    case Phase::kSeated:
      return "seated";
    case Phase::kLyingDown:
      return "lying_down";
    case Phase::kLying:
      return "lying";
    case Phase::kStandingUp:
      return "standing_up";
    case Phase::kLocomoting:
      return "locomoting";
  }
  return "unspecified";
}

const char* EndReasonName(EndReason reason) {
  switch (reason) {
    case EndReason::kUnspecified:
      return "unspecified";
    case EndReason::kBudgetExhausted:
      return "budget_exhausted";
    case EndReason::kTaskReached:
      return "task_reached";
    case EndReason::kTaskFailed:
      return "task_failed";
    case EndReason::kSessionClosed:
      return "session_closed";
  }
  return "unspecified";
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
