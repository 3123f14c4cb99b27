#include "tests/server/server_fixture.h"

#include <chrono>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

// Generous: the machines are shared and slow; a hang still fails the test.
constexpr auto kDeadline = std::chrono::seconds(60);

}  // namespace

const ServerModels& TestModels() {
  static const ServerModels* models = [] {
    absl::StatusOr<ServerModels> loaded = LoadServerModels(ServerConfig());
    EXPECT_TRUE(loaded.ok()) << loaded.status();
    return new ServerModels(loaded.ok() ? *std::move(loaded) : ServerModels());
  }();
  return *models;
}

std::vector<const samp::v1::Frame*> StreamResult::frames() const {
  std::vector<const samp::v1::Frame*> out;
  for (const samp::v1::StepFramesResponse& m : messages) {
    if (m.has_frame()) out.push_back(&m.frame());
  }
  return out;
}

const samp::v1::StreamEnd* StreamResult::end() const {
  if (messages.empty() || !messages.back().has_end()) return nullptr;
  return &messages.back().end();
}

const samp::v1::TaskPlan* StreamResult::plan() const {
  for (const samp::v1::StepFramesResponse& m : messages) {
    if (m.has_plan()) return &m.plan();
  }
  return nullptr;
}

samp::v1::StepFramesRequest Steps(const std::string& session_id, uint32_t budget,
                                  samp::v1::Pacing pacing) {
  samp::v1::StepFramesRequest request;
  request.set_session_id(session_id);
  request.set_frame_budget(budget);
  request.set_pacing(pacing);
  return request;
}

std::string Describe(const grpc::Status& status) {
  return absl::StrCat(status.error_code(), ": ", status.error_message());
}

ServerConfig TestConfig() {
  ServerConfig config;
  config.host = "127.0.0.1";
  config.port = 0;
  config.shutdown_grace_seconds = 1.0;
  config.scene_store_bytes = size_t{256} << 20;
  return config;
}

void ServerTest::TearDown() {
  stub_.reset();
  channel_.reset();
  server_.reset();
}

void ServerTest::StartServer(const ServerConfig& config) {
  server_.reset();
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(config, TestModels());
  ASSERT_TRUE(server.ok()) << server.status();
  server_ = std::move(server).value();
  ASSERT_GT(server_->port(), 0);
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(-1);
  args.SetMaxSendMessageSize(-1);
  channel_ = grpc::CreateCustomChannel(address(), grpc::InsecureChannelCredentials(), args);
  stub_ = samp::v1::MotionService::NewStub(channel_);
  box_room_id_.clear();
}

std::string ServerTest::address() const { return absl::StrCat("127.0.0.1:", server_->port()); }

grpc::Status ServerTest::SetScene(const samp::v1::SetSceneRequest& request,
                                  samp::v1::SetSceneResponse* response) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kDeadline);
  return stub_->SetScene(&context, request, response);
}

grpc::Status ServerTest::PlanPath(const samp::v1::PlanPathRequest& request,
                                  samp::v1::PlanPathResponse* response) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kDeadline);
  return stub_->PlanPath(&context, request, response);
}

samp::v1::PlanPathRequest ServerTest::PathRequest(const std::string& scene_id,
                                                  const samp::v1::Vec3& start,
                                                  const samp::v1::Vec3& goal) {
  samp::v1::PlanPathRequest request;
  request.set_scene_id(scene_id);
  *request.mutable_start() = start;
  *request.mutable_goal() = goal;
  return request;
}

grpc::Status ServerTest::CreateSession(const samp::v1::CreateSessionRequest& request,
                                       samp::v1::CreateSessionResponse* response) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kDeadline);
  return stub_->CreateSession(&context, request, response);
}

std::string NewSessionOn(samp::v1::MotionService::Stub* stub, const std::string& scene_id,
                         const samp::v1::Vec3& start, uint64_t seed, float heading) {
  samp::v1::CreateSessionRequest request;
  request.set_scene_id(scene_id);
  *request.mutable_start_position() = start;
  request.set_start_heading(heading);
  request.set_seed(seed);
  samp::v1::CreateSessionResponse response;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kDeadline);
  const grpc::Status status = stub->CreateSession(&context, request, &response);
  EXPECT_TRUE(status.ok()) << Describe(status);
  return response.session_id();
}

std::string ServerTest::NewSession(const std::string& scene_id, const samp::v1::Vec3& start,
                                   uint64_t seed) {
  return NewSessionOn(stub_.get(), scene_id, start, seed);
}

grpc::Status ServerTest::CloseSession(const std::string& session_id) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kDeadline);
  samp::v1::CloseSessionRequest request;
  request.set_session_id(session_id);
  samp::v1::CloseSessionResponse response;
  return stub_->CloseSession(&context, request, &response);
}

grpc::Status ServerTest::SampleGoals(const samp::v1::SampleGoalsRequest& request,
                                     samp::v1::SampleGoalsResponse* response) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kDeadline);
  return stub_->SampleGoals(&context, request, response);
}

StreamResult ServerTest::StepFrames(const samp::v1::StepFramesRequest& request,
                                    std::chrono::milliseconds deadline) {
  return RunStepFrames(stub_.get(), request, deadline);
}

StreamResult RunStepFrames(samp::v1::MotionService::Stub* stub,
                           const samp::v1::StepFramesRequest& request,
                           std::chrono::milliseconds deadline) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + deadline);
  StreamResult result;
  std::unique_ptr<grpc::ClientReader<samp::v1::StepFramesResponse>> reader =
      stub->StepFrames(&context, request);
  samp::v1::StepFramesResponse message;
  while (reader->Read(&message)) result.messages.push_back(std::move(message));
  result.status = reader->Finish();
  return result;
}

std::string ServerTest::BoxRoomId() {
  if (box_room_id_.empty()) {
    samp::v1::SetSceneResponse response;
    const grpc::Status status = SetScene(BoxRoom(), &response);
    EXPECT_TRUE(status.ok()) << status.error_code() << ": " << status.error_message();
    box_room_id_ = response.scene_id();
  }
  return box_room_id_;
}

void ServerTest::ExpectStillServes() {
  samp::v1::PlanPathResponse response;
  const grpc::Status status =
      PlanPath(PathRequest(BoxRoomId(), V(-3, 0, 0), V(3, 0, 0)), &response);
  ASSERT_TRUE(status.ok()) << status.error_code() << ": " << status.error_message();
  EXPECT_FALSE(response.partial());
  EXPECT_GE(response.waypoints_size(), 3);  // it bends around the crate
}

}  // namespace samp::server::testing
