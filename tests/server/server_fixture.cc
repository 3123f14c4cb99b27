#include "tests/server/server_fixture.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

// Generous: the machines are shared and slow; a hang still fails the test.
constexpr auto kDeadline = std::chrono::seconds(60);

}  // namespace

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
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(config);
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
