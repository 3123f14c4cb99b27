// A real in-process server on 127.0.0.1 (port 0) and a stub over a real
// channel to it.
#ifndef SAMP_TESTS_SERVER_SERVER_FIXTURE_H_
#define SAMP_TESTS_SERVER_SERVER_FIXTURE_H_

#include <memory>
#include <string>

#include "grpcpp/channel.h"
#include "gtest/gtest.h"
#include "samp/v1/samp.grpc.pb.h"
#include "server/config.h"
#include "server/server.h"

namespace samp::server::testing {

// A config for tests: loopback, free port, short grace.
ServerConfig TestConfig();

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override { StartServer(TestConfig()); }
  void TearDown() override;

  // (Re)starts the server with `config`; fails the test if it cannot.
  void StartServer(const ServerConfig& config);
  std::string address() const;

  grpc::Status SetScene(const samp::v1::SetSceneRequest& request,
                        samp::v1::SetSceneResponse* response);
  grpc::Status PlanPath(const samp::v1::PlanPathRequest& request,
                        samp::v1::PlanPathResponse* response);
  samp::v1::PlanPathRequest PathRequest(const std::string& scene_id, const samp::v1::Vec3& start,
                                        const samp::v1::Vec3& goal);

  // Uploads BoxRoom() (once per test) and returns its id.
  std::string BoxRoomId();
  // Asserts the server still answers: a BoxRoom path around the crate.
  void ExpectStillServes();

  std::unique_ptr<Server> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<samp::v1::MotionService::Stub> stub_;

 private:
  std::string box_room_id_;
};

}  // namespace samp::server::testing

#endif  // SAMP_TESTS_SERVER_SERVER_FIXTURE_H_
