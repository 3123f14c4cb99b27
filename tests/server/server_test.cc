// The in-process Server: start, health, reflection, graceful shutdown.
#include "server/server.h"

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/dynamic_message.h"
#include "google/protobuf/message.h"
#include "grpcpp/client_context.h"
#include "grpcpp/completion_queue.h"
#include "grpcpp/generic/generic_stub.h"
#include "grpcpp/support/byte_buffer.h"
#include "gtest/gtest.h"
#include "server/config.h"
#include "server/grpc_health_v1.grpc.pb.h"
#include "server/health_probe.h"
#include "tests/server/server_fixture.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

using LifecycleTest = ServerTest;

TEST_F(LifecycleTest, HealthIsServingForTheServiceAndTheServer) {
  absl::StatusOr<ServingStatus> service = CheckHealth(address(), kServiceName, 10);
  ASSERT_TRUE(service.ok()) << service.status();
  EXPECT_EQ(*service, ServingStatus::kServing);
  absl::StatusOr<ServingStatus> overall = CheckHealth(address(), "", 10);
  ASSERT_TRUE(overall.ok()) << overall.status();
  EXPECT_EQ(*overall, ServingStatus::kServing);
}

TEST_F(LifecycleTest, HealthOfAnUnknownServiceIsNotFound) {
  absl::StatusOr<ServingStatus> status = CheckHealth(address(), "no.such.Service", 10);
  EXPECT_EQ(status.status().code(), absl::StatusCode::kNotFound) << status.status();
}

TEST_F(LifecycleTest, HealthTurnsNotServingWhenShutdownBegins) {
  auto health = grpc::health::v1::Health::NewStub(channel_);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(kServiceName);
  auto watch = health->Watch(&context, request);
  grpc::health::v1::HealthCheckResponse update;
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), grpc::health::v1::HealthCheckResponse::SERVING);

  // The open Watch holds the shutdown for its whole grace period.
  std::thread stopper([this] { server_->Shutdown(/*grace_seconds=*/2.0); });
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  context.TryCancel();
  while (watch->Read(&update)) {
  }
  watch->Finish();
  stopper.join();

  // Stopped: the probe fails (nothing answers).
  absl::StatusOr<ServingStatus> after = CheckHealth(address(), kServiceName, 2);
  EXPECT_FALSE(after.ok() && *after == ServingStatus::kServing);
}

TEST_F(LifecycleTest, KeepsServingThroughTheShutdownNotice) {
  ServerConfig config = TestConfig();
  config.shutdown_notice_seconds = 1.0;
  StartServer(config);
  std::thread stopper([this] { server_->Shutdown(/*grace_seconds=*/0.5); });
  // Health says NOT_SERVING at once ...
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  absl::StatusOr<ServingStatus> health;
  do {
    health = CheckHealth(address(), kServiceName, 2);
  } while (health.ok() && *health == ServingStatus::kServing &&
           std::chrono::steady_clock::now() < deadline);
  ASSERT_TRUE(health.ok()) << health.status();
  EXPECT_EQ(*health, ServingStatus::kNotServing);
  // ... but calls are still answered during the notice ...
  samp::v1::SetSceneResponse response;
  EXPECT_TRUE(SetScene(BoxRoom(), &response).ok());
  stopper.join();
  // ... and refused once it is over.
  EXPECT_EQ(SetScene(BoxRoom(), &response).error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(LifecycleTest, CallsAfterShutdownFailUnavailable) {
  server_->Shutdown(0.5);
  samp::v1::SetSceneResponse response;
  EXPECT_EQ(SetScene(BoxRoom(), &response).error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(LifecycleTest, ShutdownIsIdempotentAndWaitReturnsAfterIt) {
  std::thread waiter([this] { server_->Wait(); });
  std::vector<std::thread> stoppers;
  for (int i = 0; i < 3; ++i) stoppers.emplace_back([this] { server_->Shutdown(0.5); });
  for (std::thread& t : stoppers) t.join();
  waiter.join();
  server_->Shutdown(0.5);
  server_->Wait();
}

TEST_F(LifecycleTest, ShutdownAnswersCallsInFlight) {
  // Several uploads in flight (and queued for the single worker) when the
  // shutdown begins: every one is answered, none hangs.
  ServerConfig config = TestConfig();
  config.worker_threads = 1;
  StartServer(config);
  constexpr int kUploads = 4;
  std::vector<grpc::Status> statuses(kUploads);
  std::vector<std::thread> clients;
  for (int i = 0; i < kUploads; ++i) {
    clients.emplace_back([&, i] {
      samp::v1::SetSceneRequest request = BoxRoomWithEnclosure();
      request.mutable_objects(1)->mutable_transform()->mutable_translation()->set_x(0.1f * i);
      samp::v1::SetSceneResponse response;
      statuses[i] = SetScene(request, &response);
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  server_->Shutdown(5.0);
  for (std::thread& t : clients) t.join();
  for (const grpc::Status& status : statuses) {
    EXPECT_THAT(status.error_code(),
                ::testing::AnyOf(grpc::StatusCode::OK, grpc::StatusCode::UNAVAILABLE,
                                 grpc::StatusCode::CANCELLED))
        << status.error_message();
  }
}

// Lists the services via grpc.reflection.v1alpha (its message types come
// from gRPC's reflection library, which the server links).
std::vector<std::string> ListServicesByReflection(const std::shared_ptr<grpc::Channel>& channel) {
  const google::protobuf::DescriptorPool* pool = google::protobuf::DescriptorPool::generated_pool();
  const google::protobuf::Descriptor* request_type =
      pool->FindMessageTypeByName("grpc.reflection.v1alpha.ServerReflectionRequest");
  const google::protobuf::Descriptor* response_type =
      pool->FindMessageTypeByName("grpc.reflection.v1alpha.ServerReflectionResponse");
  if (request_type == nullptr || response_type == nullptr) {
    ADD_FAILURE() << "reflection messages are not linked in";
    return {};
  }
  google::protobuf::MessageFactory* factory = google::protobuf::MessageFactory::generated_factory();
  std::unique_ptr<google::protobuf::Message> request(factory->GetPrototype(request_type)->New());
  request->GetReflection()->SetString(request.get(), request_type->FindFieldByName("list_services"),
                                      "");
  const std::string request_bytes = request->SerializeAsString();

  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  grpc::CompletionQueue cq;
  auto call = stub.PrepareCall(
      &context, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  auto step = [&cq](int expected_tag) {
    void* tag = nullptr;
    bool ok = false;
    const bool got = cq.Next(&tag, &ok);
    EXPECT_TRUE(got && ok) << "step " << expected_tag;
    EXPECT_EQ(tag, reinterpret_cast<void*>(expected_tag));
    return got && ok;
  };
  call->StartCall(reinterpret_cast<void*>(1));
  if (!step(1)) return {};
  grpc::Slice slice(request_bytes);
  grpc::ByteBuffer out(&slice, 1);
  call->Write(out, reinterpret_cast<void*>(2));
  if (!step(2)) return {};
  call->WritesDone(reinterpret_cast<void*>(3));
  if (!step(3)) return {};
  grpc::ByteBuffer in;
  call->Read(&in, reinterpret_cast<void*>(4));
  if (!step(4)) return {};
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(5));
  step(5);
  EXPECT_TRUE(status.ok()) << status.error_message();

  std::vector<grpc::Slice> slices;
  EXPECT_TRUE(in.Dump(&slices).ok());
  std::string response_bytes;
  for (const grpc::Slice& s : slices) {
    response_bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  std::unique_ptr<google::protobuf::Message> response(factory->GetPrototype(response_type)->New());
  EXPECT_TRUE(response->ParseFromString(response_bytes));
  const google::protobuf::Message& list = response->GetReflection()->GetMessage(
      *response, response_type->FindFieldByName("list_services_response"));
  const google::protobuf::FieldDescriptor* service_field =
      list.GetDescriptor()->FindFieldByName("service");
  std::vector<std::string> names;
  for (int i = 0; i < list.GetReflection()->FieldSize(list, service_field); ++i) {
    const google::protobuf::Message& service =
        list.GetReflection()->GetRepeatedMessage(list, service_field, i);
    names.push_back(service.GetReflection()->GetString(
        service, service.GetDescriptor()->FindFieldByName("name")));
  }
  cq.Shutdown();
  void* tag;
  bool ok;
  while (cq.Next(&tag, &ok)) {
  }
  return names;
}

TEST_F(LifecycleTest, ReflectionListsTheServices) {
  const std::vector<std::string> services = ListServicesByReflection(channel_);
  EXPECT_THAT(services, Contains(std::string(kServiceName)));
  EXPECT_THAT(services, Contains(std::string("grpc.health.v1.Health")));
}

TEST(ServerStartTest, InvalidConfigIsRejectedNamingTheField) {
  ServerConfig config = TestConfig();
  config.worker_threads = 0;
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(config);
  EXPECT_EQ(server.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(server.status().message(), HasSubstr("worker_threads"));
}

TEST(ServerStartTest, BusyPortIsAnError) {
  absl::StatusOr<std::unique_ptr<Server>> first = Server::Start(TestConfig());
  ASSERT_TRUE(first.ok()) << first.status();
  ServerConfig config = TestConfig();
  config.port = (*first)->port();
  absl::StatusOr<std::unique_ptr<Server>> second = Server::Start(config);
  EXPECT_FALSE(second.ok());
}

TEST(ServerStartTest, LoadsTheShippedNetworksByDefault) {
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(TestConfig());
  ASSERT_TRUE(server.ok()) << server.status();
}

TEST(ServerStartTest, AMissingWeightFileIsAnErrorNamingIt) {
  ServerConfig config = TestConfig();
  config.motionnet_path = "/nonexistent/motionnet.safetensors";
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(config);
  ASSERT_FALSE(server.ok());
  EXPECT_THAT(server.status().message(),
              HasSubstr("motionnet_path '/nonexistent/motionnet.safetensors'"));
}

TEST(ServerStartTest, AWeightFileOfTheWrongNetworkIsAnErrorNamingIt) {
  ServerConfig config = TestConfig();
  config.goalnet_path = config.motionnet_path;  // a MotionNet where GoalNet is wanted
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(config);
  ASSERT_FALSE(server.ok());
  EXPECT_THAT(server.status().message(),
              HasSubstr(absl::StrCat("goalnet_path '", config.motionnet_path, "'")));
}

TEST(ServerStartTest, NullNetworksAreRejected) {
  ServerModels models = TestModels();
  models.goal_net = nullptr;
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(TestConfig(), models);
  EXPECT_EQ(server.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(server.status().message(), HasSubstr("models.goal_net"));
}

}  // namespace
}  // namespace samp::server::testing
