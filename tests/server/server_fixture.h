// A real in-process server on 127.0.0.1 (port 0) and a stub over a real
// channel to it.
#ifndef SAMP_TESTS_SERVER_SERVER_FIXTURE_H_
#define SAMP_TESTS_SERVER_SERVER_FIXTURE_H_

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "grpcpp/channel.h"
#include "gtest/gtest.h"
#include "samp/v1/samp.grpc.pb.h"
#include "server/config.h"
#include "server/server.h"

namespace samp::server::testing {

// A config for tests: loopback, free port, short grace.
ServerConfig TestConfig();

// The shipped networks (models/), loaded once per test binary; every test
// server shares them. Fails the calling test if they cannot be loaded.
const ServerModels& TestModels();

// Everything one StepFrames call returned.
struct StreamResult {
  grpc::Status status;
  std::vector<samp::v1::StepFramesResponse> messages;

  std::vector<const samp::v1::Frame*> frames() const;
  // The last message's end; nullptr if the stream did not end with one.
  const samp::v1::StreamEnd* end() const;
  // The plan, if one was sent.
  const samp::v1::TaskPlan* plan() const;
};

// One StepFrames call run to its end (or `deadline`) on `stub`, every
// message kept. Thread-safe (stubs are).
StreamResult RunStepFrames(samp::v1::MotionService::Stub* stub,
                           const samp::v1::StepFramesRequest& request,
                           std::chrono::milliseconds deadline = std::chrono::seconds(120));
// A session at `start` (heading `heading`) with `seed` on `stub`; fails the
// test (and returns "") if CreateSession does.
std::string NewSessionOn(samp::v1::MotionService::Stub* stub, const std::string& scene_id,
                         const samp::v1::Vec3& start, uint64_t seed, float heading = 0.0f);

// A StepFrames request: `budget` frames of `session_id`'s current command.
samp::v1::StepFramesRequest Steps(const std::string& session_id, uint32_t budget,
                                  samp::v1::Pacing pacing = samp::v1::PACING_AS_FAST_AS_POSSIBLE);

// "CODE: message", for assertion output.
std::string Describe(const grpc::Status& status);

// The status has `code` and its message contains `substring`.
#define EXPECT_CODE(status, code, substring)                                          \
  do {                                                                                \
    const grpc::Status& s_ = (status);                                                \
    EXPECT_EQ(s_.error_code(), (code)) << Describe(s_);                               \
    EXPECT_THAT(s_.error_message(), ::testing::HasSubstr(substring)) << Describe(s_); \
  } while (false)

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

  grpc::Status CreateSession(const samp::v1::CreateSessionRequest& request,
                             samp::v1::CreateSessionResponse* response);
  // A session at `start` (heading 0) with `seed`; fails the test (and returns
  // "") if CreateSession does.
  std::string NewSession(const std::string& scene_id, const samp::v1::Vec3& start,
                         uint64_t seed = 1);
  grpc::Status CloseSession(const std::string& session_id);
  grpc::Status SampleGoals(const samp::v1::SampleGoalsRequest& request,
                           samp::v1::SampleGoalsResponse* response);
  // Runs one StepFrames call to its end (or `deadline`) and keeps every
  // message.
  StreamResult StepFrames(const samp::v1::StepFramesRequest& request,
                          std::chrono::milliseconds deadline = std::chrono::seconds(120));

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
