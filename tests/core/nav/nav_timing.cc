// Prints NavMesh::Build and FindPath timings for an 8 x 6 m furnished room,
// and what creating a Detour query object per call would cost instead of
// borrowing one from the pool. A measurement tool, not a test: timings on
// shared machines are too noisy to assert.
#include <DetourNavMesh.h>
#include <DetourNavMeshQuery.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "core/nav/navmesh.h"
#include "tests/core/nav/nav_test_support.h"

namespace {

using Clock = std::chrono::steady_clock;
using samp::nav::Vec3;

double Micros(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

struct Summary {
  double mean, p50, p99, max;
};

Summary Summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  return {sum / v.size(), v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 99 / 100)],
          v.back()};
}

}  // namespace

int main() {
  constexpr float kDeg = 3.14159265f / 180.0f;
  samp::nav::testing::RoomBuilder room(0, 0, 8, 6);
  room.Walls()
      .Box(1.5f, 1.5f, 2.7f, 2.3f, 0.75f)
      .Box(4.0f, 2.6f, 4.8f, 3.4f, 1.0f)
      .Box(2.0f, 4.2f, 2.4f, 4.6f, 2.5f)
      .Box(5.0f, 4.7f, 7.9f, 5.9f, 0.45f)
      .Box(6.3f, 0.1f, 7.9f, 0.7f, 1.5f)
      .RotatedBox(6.3f, 2.2f, 0.4f, 0.3f, 30 * kDeg, 0.8f);
  const samp::nav::NavInput input = room.Input();
  samp::nav::AgentParams agent;  // radius 0.25 m

  std::vector<double> build_us;
  std::unique_ptr<const samp::nav::NavMesh> mesh;
  for (int i = 0; i < 30; ++i) {
    const auto t0 = Clock::now();
    auto built = samp::nav::NavMesh::Build(input, agent);
    build_us.push_back(Micros(Clock::now() - t0));
    if (!built.ok()) {
      std::printf("build failed: %s\n", built.status().ToString().c_str());
      return 1;
    }
    mesh = std::move(built).value();
  }
  const Summary b = Summarise(build_us);
  std::printf(
      "Build 8x6 m room, %zu walkable + %zu obstacle triangles, radius %.2f: %d polygons, "
      "%zu bytes\n  build ms: mean %.2f p50 %.2f max %.2f (30 runs)\n",
      input.walkable.triangles.size(), input.obstacles.triangles.size(), agent.radius,
      mesh->polygon_count(), mesh->MemoryBytes(), b.mean / 1e3, b.p50 / 1e3, b.max / 1e3);

  std::mt19937 rng(1);
  std::uniform_real_distribution<float> x(0.2f, 7.8f);
  std::uniform_real_distribution<float> z(0.2f, 5.8f);
  std::vector<std::pair<Vec3, Vec3>> queries;
  for (int i = 0; i < 2000; ++i)
    queries.emplace_back(Vec3(x(rng), 0, z(rng)), Vec3(x(rng), 0, z(rng)));
  for (const auto& [s, g] : queries) (void)mesh->FindPath(s, g);  // warm the pool and caches
  std::vector<double> query_us;
  int partial = 0;
  size_t waypoints = 0;
  for (int round = 0; round < 5; ++round) {
    for (const auto& [s, g] : queries) {
      const auto t0 = Clock::now();
      auto path = mesh->FindPath(s, g);
      query_us.push_back(Micros(Clock::now() - t0));
      if (path.ok()) {
        partial += path->partial;
        waypoints += path->waypoints.size();
      }
    }
  }
  const Summary q = Summarise(query_us);
  std::printf(
      "FindPath, %zu random queries (start/goal anywhere, also on furniture):\n"
      "  us: mean %.2f p50 %.2f p99 %.2f max %.2f; %.1f waypoints/path, %d partial\n",
      query_us.size(), q.mean, q.p50, q.p99, q.max,
      static_cast<double>(waypoints) / query_us.size(), partial);

  // What a query object per call would add (allocation + init of 4096 nodes).
  dtNavMesh* nav = dtAllocNavMesh();
  std::vector<double> create_us;
  for (int i = 0; i < 2000; ++i) {
    const auto t0 = Clock::now();
    dtNavMeshQuery* query = dtAllocNavMeshQuery();
    query->init(nav, 4096);
    dtFreeNavMeshQuery(query);
    create_us.push_back(Micros(Clock::now() - t0));
  }
  dtFreeNavMesh(nav);
  const Summary c = Summarise(create_us);
  std::printf("dtNavMeshQuery create+init(4096)+free per call: us mean %.2f p50 %.2f p99 %.2f\n",
              c.mean, c.p50, c.p99);
  return 0;
}
