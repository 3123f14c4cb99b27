// Peak memory of the worst whole SetScene the default limits allow: a real
// in-process server and client in a child process each (its peak resident
// set, ru_maxrss), printed for docs/reliability.md next to the Kubernetes
// memory limit (deploy/k8s: 8 Gi, of which the scene store 2 GiB). The scene is as large as every limit
// lets it be at once: two objects of (nearly) max_object_triangles each,
// sent as triangle soups (three vertices a triangle, the largest request
// those triangles make), spread so that the occupancy field is near
// max_occupancy_cells, on a floor whose default navmesh is near
// max_nav_heightfield_cells columns (and whose floor map is at its cell
// bound). Two more children give the baselines: the server with a small
// scene, and the server with the same request built and serialized but not
// sent (the in-process client's share, which a real server does not hold).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "gtest/gtest.h"
#include "tests/server/server_fixture.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

struct ChildResult {
  double peak_mib = -1;  // ru_maxrss
  int code = -1;         // the SetScene's status code; -1 if none was sent
  double build_seconds = 0;
  double wall_seconds = 0;
};

// Runs `work` in a child (which must not share the parent's gRPC state:
// the parent starts none) and returns its peak resident set with what
// `work` wrote to the pipe.
ChildResult InChild(const std::function<ChildResult()>& work) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const ChildResult r = work();
    (void)!write(fds[1], &r, sizeof(r));
    _exit(0);
  }
  close(fds[1]);
  ChildResult r;
  if (read(fds[0], &r, sizeof(r)) != static_cast<ssize_t>(sizeof(r))) r = {};
  close(fds[0]);
  int status = 0;
  rusage usage{};
  if (pid < 0 || wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status)) return {};
  r.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  return r;
}

// An n x n grid of quads over a `side` m square centred at the origin, as a
// soup of 2 n^2 triangles, its height a ripple in [0, height] so that the
// occupancy field spans the height too.
samp::v1::SceneObject RippleSoup(const std::string& id, int n, float side, float height,
                                 float phase) {
  samp::v1::SceneObject object;
  object.set_id(id);
  object.set_category(samp::v1::OBJECT_CATEGORY_OBSTACLE);
  samp::v1::TriangleArrays* arrays = object.mutable_mesh()->mutable_triangles();
  arrays->mutable_positions()->Reserve(18 * n * n);
  arrays->mutable_indices()->Reserve(6 * n * n);
  const auto point = [&](int i, int j) {
    const float x = side * (static_cast<float>(i) / n - 0.5f);
    const float z = side * (static_cast<float>(j) / n - 0.5f);
    const float y = 0.5f * height * (1.0f + std::sin(0.7f * x + phase) * std::cos(0.5f * z));
    arrays->add_positions(x);
    arrays->add_positions(y);
    arrays->add_positions(z);
  };
  uint32_t next = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      point(i, j), point(i, j + 1), point(i + 1, j);
      point(i + 1, j), point(i, j + 1), point(i + 1, j + 1);
      for (int k = 0; k < 6; ++k) arrays->add_indices(next++);
    }
  }
  return object;
}

samp::v1::SetSceneRequest WorstScene(const RequestLimits& limits) {
  samp::v1::SetSceneRequest request;
  // The default agent's cells are 1/12 m; 1 % margin for the rounding.
  const float floor_side =
      0.99f * std::sqrt(static_cast<float>(limits.max_nav_heightfield_cells)) / 12.0f;
  *request.add_objects() = BoxObject("floor", samp::v1::OBJECT_CATEGORY_FLOOR, -floor_side / 2,
                                     -0.1f, -floor_side / 2, floor_side / 2, 0, floor_side / 2);
  // Two objects share the scene's triangles (the floor has 12).
  const size_t per_object =
      std::min(limits.max_object_triangles, (limits.max_scene_triangles - 12) / 2);
  const int n = static_cast<int>(std::floor(std::sqrt(per_object / 2.0)));
  // 5 cm cells: 2.5 m of height is 50 cells and the field's padding 4 more;
  // 95 % of max_occupancy_cells in the square.
  constexpr float kHeight = 2.5f;
  const float side =
      0.05f * std::sqrt(0.95f * static_cast<float>(limits.max_occupancy_cells) / 54.0f);
  *request.add_objects() = RippleSoup("ripple_a", n, side, kHeight, 0.0f);
  *request.add_objects() = RippleSoup("ripple_b", n, side, kHeight, 1.5f);
  return request;
}

// A real server in this process, and a client over loopback sending
// `request` (unless `send` is false: then it is only serialized).
ChildResult ServeOne(const std::function<samp::v1::SetSceneRequest()>& make, bool send) {
  ChildResult result;
  ServerConfig config = TestConfig();
  config.scene_store_bytes = size_t{4} << 30;
  absl::StatusOr<std::unique_ptr<Server>> server = Server::Start(config, TestModels());
  if (!server.ok()) return result;
  const samp::v1::SetSceneRequest request = make();
  if (!send) {
    volatile size_t bytes = request.SerializeAsString().size();
    (void)bytes;
    return result;
  }
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(-1);
  args.SetMaxReceiveMessageSize(-1);
  auto stub = samp::v1::MotionService::NewStub(grpc::CreateCustomChannel(
      "127.0.0.1:" + std::to_string((*server)->port()), grpc::InsecureChannelCredentials(), args));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(600));
  samp::v1::SetSceneResponse response;
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = stub->SetScene(&context, request, &response);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.code = status.error_code();
  result.build_seconds = response.build_seconds();
  if (!status.ok()) std::fprintf(stderr, "SetScene: %s\n", Describe(status).c_str());
  return result;
}

TEST(SceneMemoryTest, TheWorstSetSceneTheLimitsAllowFitsThePodLimit) {
  const RequestLimits limits;
  const samp::v1::SetSceneRequest probe = WorstScene(limits);
  const double request_mib = static_cast<double>(probe.ByteSizeLong()) / (1 << 20);
  ASSERT_LE(probe.ByteSizeLong(), limits.max_message_bytes);

  const ChildResult small = InChild([] { return ServeOne(BoxRoom, true); });
  const ChildResult unsent =
      InChild([&] { return ServeOne([&] { return WorstScene(limits); }, false); });
  const ChildResult worst =
      InChild([&] { return ServeOne([&] { return WorstScene(limits); }, true); });
  std::printf(
      "Worst SetScene the default limits allow (%d objects, %.1f MiB request), peak resident "
      "memory of the process (MiB):\n"
      "  server with the 10 m BoxRoom:                   %7.0f\n"
      "  server, the worst request built, not sent:      %7.0f\n"
      "  server building the worst scene (and client):   %7.0f  (build %.1f s, call %.1f s, "
      "status %d)\n"
      "  so the server's share about:                    %7.0f\n",
      probe.objects_size(), request_mib, small.peak_mib, unsent.peak_mib, worst.peak_mib,
      worst.build_seconds, worst.wall_seconds, worst.code,
      worst.peak_mib - (unsent.peak_mib - small.peak_mib));
  ASSERT_EQ(worst.code, 0) << "the worst scene the limits allow must build";
  ASSERT_GT(small.peak_mib, 0);
  // The deployment gives a pod 8 GiB, 2 GiB of it to the store: two such
  // builds at once (--worker_threads=2) must fit the other 6 GiB. Printed
  // here for docs/reliability.md; one build is asserted to fit with room.
  std::printf("  two such builds at once, store empty, about:    %7.0f\n",
              2 * (worst.peak_mib - small.peak_mib) + small.peak_mib);
  EXPECT_LT(worst.peak_mib, 6.0 * 1024);
}

}  // namespace
}  // namespace samp::server::testing
