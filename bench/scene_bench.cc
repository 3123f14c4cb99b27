// SetScene, PlanPath and interaction-grid benchmarks on the demo room and on
// a 200k-triangle scene.
//
//   build/release/bench/scene_bench --benchmark_format=json
//
// Latency benchmarks report p50/p99 in microseconds as counters (computed from
// every timed call), because a mean hides the tail a game server feels.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "client/cli/scene_spec.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/nav/navmesh.h"
#include "core/scene/mesh.h"
#include "core/scene/scene.h"
#include "samp/client/client.h"
#include "server/server.h"

namespace {

using samp::geometry::Vec3;

// The demo room's objects, loaded once (catalog reading is not what SetScene
// costs: clients send meshes).
const std::vector<samp::furniture::PlacedObject>& DemoRoom() {
  static const auto* room = [] {
    auto catalog = samp::furniture::Catalog::Open(std::string(samp::furniture::kDefaultCc0Library));
    if (!catalog.ok()) {
      std::fprintf(stderr, "cannot open the furniture library: %s\n",
                   std::string(catalog.status().message()).c_str());
      std::abort();
    }
    auto objects = samp::furniture::BuildDemoRoom(**catalog);
    if (!objects.ok()) std::abort();
    return new std::vector<samp::furniture::PlacedObject>(*std::move(objects));
  }();
  return *room;
}

// A unit sphere subdivided `levels` times: 20 * 4^levels triangles.
samp::scene::TriangleMesh Icosphere(int levels, float radius) {
  samp::scene::TriangleMesh mesh;
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  for (const Vec3& v : {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
                        Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
                        Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)}) {
    mesh.vertices.push_back(v.normalized() * radius);
  }
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& tri : mesh.triangles) {
      uint32_t mid[3];
      for (int e = 0; e < 3; ++e) {
        const Vec3 m = (mesh.vertices[tri[e]] + mesh.vertices[tri[(e + 1) % 3]]).normalized();
        mid[e] = static_cast<uint32_t>(mesh.vertices.size());
        mesh.vertices.push_back(m * radius);  // not shared: repair welds them
      }
      next.push_back({tri[0], mid[0], mid[2]});
      next.push_back({tri[1], mid[1], mid[0]});
      next.push_back({tri[2], mid[2], mid[1]});
      next.push_back({mid[0], mid[1], mid[2]});
    }
    mesh.triangles = std::move(next);
  }
  return mesh;
}

// The demo room plus finely tessellated boulders along the south wall: ~200k
// triangles.
std::vector<samp::furniture::PlacedObject> LargeRoom() {
  std::vector<samp::furniture::PlacedObject> objects = DemoRoom();
  size_t triangles = 0;
  for (const auto& object : objects) triangles += object.local_mesh.triangles.size();
  for (int n = 0; triangles < 200'000; ++n) {
    samp::furniture::PlacedObject rock;
    rock.id = "boulder_" + std::to_string(n);
    rock.category = samp::scene::ObjectCategory::kObstacle;
    rock.local_mesh = Icosphere(5, 0.15f);  // 20480 triangles
    rock.pose = samp::geometry::YawTranslation(0, Vec3(-3.5f + 0.6f * n, 0.15f, -2.7f));
    triangles += rock.local_mesh.triangles.size();
    objects.push_back(std::move(rock));
  }
  return objects;
}

std::vector<samp::scene::ObjectInput> DemoInputs() {
  return samp::furniture::ToObjectInputs(DemoRoom());
}
std::vector<samp::scene::ObjectInput> LargeInputs() {
  return samp::furniture::ToObjectInputs(LargeRoom());
}

void BuildSceneAndNavMesh(benchmark::State& state,
                          const std::vector<samp::scene::ObjectInput>& inputs) {
  size_t triangles = 0;
  for (auto _ : state) {
    auto scene = samp::scene::Scene::Build(inputs, {});
    if (!scene.ok()) {
      state.SkipWithError(std::string(scene.status().message()).c_str());
      return;
    }
    auto navmesh = samp::nav::NavMesh::Build(samp::nav::NavInputFromScene(**scene), {});
    if (!navmesh.ok()) {
      state.SkipWithError(std::string(navmesh.status().message()).c_str());
      return;
    }
    triangles = (*scene)->triangle_count();
    benchmark::DoNotOptimize(navmesh);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}

// Scene::Build (repair, occupancy field, grids) + the default navmesh: the
// core of SetScene.
void BM_BuildScene_DemoRoom(benchmark::State& state) { BuildSceneAndNavMesh(state, DemoInputs()); }
BENCHMARK(BM_BuildScene_DemoRoom)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_BuildScene_200kTriangles(benchmark::State& state) {
  BuildSceneAndNavMesh(state, LargeInputs());
}
BENCHMARK(BM_BuildScene_200kTriangles)->Unit(benchmark::kMillisecond)->UseRealTime();

// `count` posts (0.3 x 0.5 x 0.3 m boxes) on a 1 m lattice over a 24 x 24 m
// floor, row by row from a corner: the walkways between them are 0.7 m,
// 0.2 m of navigable floor for the default agent, so one region holds
// hundreds of holes. The scene of issue 16's slow builds (511 boxes took
// 149.5 s, nearly all of it in the navmesh); scattered boxes are easy.
std::vector<samp::scene::ObjectInput> LatticeOfPosts(int count) {
  std::vector<samp::scene::ObjectInput> inputs;
  samp::scene::ObjectInput floor;
  floor.id = "floor";
  floor.category = samp::scene::ObjectCategory::kFloor;
  floor.local_mesh = samp::scene::BoxMesh(Vec3(-12, -0.1f, -12), Vec3(12, 0, 12));
  inputs.push_back(std::move(floor));
  constexpr int kPerRow = 23;
  for (int i = 0; i < count; ++i) {
    samp::scene::ObjectInput post;
    post.id = "post_" + std::to_string(i);
    post.category = samp::scene::ObjectCategory::kObstacle;
    const Vec3 c(-11.4f + static_cast<float>(i / kPerRow), 0,
                 -11.4f + static_cast<float>(i % kPerRow));
    post.local_mesh = samp::scene::BoxMesh(c - Vec3(0.15f, 0, 0.15f), c + Vec3(0.15f, 0.5f, 0.15f));
    inputs.push_back(std::move(post));
  }
  return inputs;
}

// The navmesh stage alone, by post count (state.range(0)).
void BM_NavMesh_LatticeOfPosts(benchmark::State& state) {
  auto scene = samp::scene::Scene::Build(LatticeOfPosts(static_cast<int>(state.range(0))), {});
  if (!scene.ok()) {
    state.SkipWithError(std::string(scene.status().message()).c_str());
    return;
  }
  const samp::nav::NavInput input = samp::nav::NavInputFromScene(**scene);
  for (auto _ : state) {
    auto navmesh = samp::nav::NavMesh::Build(input, {});
    if (!navmesh.ok()) {
      state.SkipWithError(std::string(navmesh.status().message()).c_str());
      return;
    }
    benchmark::DoNotOptimize(navmesh);
  }
}
BENCHMARK(BM_NavMesh_LatticeOfPosts)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(500)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// `slabs` floor slabs of 100 x 100 m stacked 0.3 m apart (12 triangles
// each): the layered work of nav::NavBuildOptions (2 spans a column a
// slab). The bounds on it are lifted here to time what they refuse.
void BM_NavMesh_StackedSlabs(benchmark::State& state) {
  samp::nav::NavInput input;
  for (int i = 0; i < state.range(0); ++i) {
    const float y = 0.3f * static_cast<float>(i);
    input.walkable.Append(samp::scene::BoxMesh(Vec3(0, y - 0.05f, 0), Vec3(100, y, 100)));
  }
  input.bounds = input.walkable.Bounds();
  samp::nav::NavBuildOptions options;
  options.max_spans = 1e15;
  options.max_layer_work = 1e15;
  options.max_seconds = 1e6;
  const double columns = samp::nav::HeightfieldSizeFor(input.bounds, {}, options).columns();
  for (auto _ : state) {
    auto navmesh = samp::nav::NavMesh::Build(input, {}, options);
    if (!navmesh.ok()) {
      state.SkipWithError(std::string(navmesh.status().message()).c_str());
      return;
    }
    benchmark::DoNotOptimize(navmesh);
  }
  const double spans_per_column = 2.0 * static_cast<double>(state.range(0));
  state.counters["work_M"] = columns * spans_per_column * spans_per_column / 1e6;
}
BENCHMARK(BM_NavMesh_StackedSlabs)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(12)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

// A local server and client for the end-to-end benchmarks.
struct Loopback {
  std::unique_ptr<samp::server::Server> server;
  std::unique_ptr<samp::client::Client> client;
  static Loopback& Get() {
    static Loopback* loop = [] {
      samp::server::ServerConfig config;
      config.host = "127.0.0.1";
      config.port = 0;
      auto server = samp::server::Server::Start(config);
      if (!server.ok()) std::abort();
      auto* l = new Loopback;
      l->server = *std::move(server);
      l->client = samp::client::Client::Connect("127.0.0.1:" + std::to_string(l->server->port()));
      return l;
    }();
    return *loop;
  }
};

// SetScene through gRPC on loopback: serialisation, hashing, validation,
// import, Scene::Build and the navmesh. Each iteration renames one object so
// that the content hash differs and the server really builds.
void SetSceneOverGrpc(benchmark::State& state, samp::client::SceneSpec spec) {
  Loopback& loop = Loopback::Get();
  // Google Benchmark calls this function several times: keep names unique
  // across calls.
  static int64_t round = 0;
  double server_seconds = 0;
  for (auto _ : state) {
    spec.objects[0].id = "floor_" + std::to_string(round++);
    auto info = loop.client->SetScene(spec);
    if (!info.ok() || info.value().already_present) {
      state.SkipWithError(info.ok() ? "scene unexpectedly present" : info.error().message.c_str());
      return;
    }
    server_seconds += info.value().build_seconds;
  }
  state.counters["server_build_ms"] =
      benchmark::Counter(1000 * server_seconds / static_cast<double>(state.iterations()));
}

void BM_SetScene_DemoRoom_Grpc(benchmark::State& state) {
  SetSceneOverGrpc(state, samp::cli::ToSceneSpec(DemoRoom()));
}
BENCHMARK(BM_SetScene_DemoRoom_Grpc)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SetScene_200kTriangles_Grpc(benchmark::State& state) {
  SetSceneOverGrpc(state, samp::cli::ToSceneSpec(LargeRoom()));
}
BENCHMARK(BM_SetScene_200kTriangles_Grpc)->Unit(benchmark::kMillisecond)->UseRealTime();

// Random floor points of the demo room, away from the walls.
std::vector<Vec3> RandomFloorPoints(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(-3.6f, 3.6f), z(-2.6f, 2.6f);
  std::vector<Vec3> points;
  for (size_t i = 0; i < n; ++i) points.emplace_back(x(rng), 0.0f, z(rng));
  return points;
}

void ReportPercentiles(benchmark::State& state, std::vector<double> micros) {
  if (micros.empty()) return;
  std::sort(micros.begin(), micros.end());
  auto at = [&](double q) { return micros[static_cast<size_t>(q * (micros.size() - 1))]; };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = micros.back();
}

template <typename Fn>
void TimedLoop(benchmark::State& state, Fn&& call) {
  std::vector<double> micros;
  micros.reserve(1 << 16);
  size_t i = 0;
  for (auto _ : state) {
    const auto begin = std::chrono::steady_clock::now();
    call(i++);
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - begin)
            .count());
  }
  ReportPercentiles(state, std::move(micros));
}

// PlanPath in process: NavMesh::FindPath between random floor points (some
// land in furniture and are snapped; some are partial).
void BM_PlanPath_InProcess(benchmark::State& state) {
  static auto scene = samp::scene::Scene::Build(DemoInputs(), {});
  static auto navmesh = samp::nav::NavMesh::Build(samp::nav::NavInputFromScene(**scene), {});
  const std::vector<Vec3> points = RandomFloorPoints(4096, 7);
  size_t errors = 0;
  TimedLoop(state, [&](size_t i) {
    auto path = (*navmesh)->FindPath(points[i % 4096], points[(i * 7 + 1) % 4096]);
    if (!path.ok()) ++errors;
    benchmark::DoNotOptimize(path);
  });
  state.counters["errors"] = static_cast<double>(errors);
}
BENCHMARK(BM_PlanPath_InProcess)->Unit(benchmark::kMicrosecond);

// PlanPath through gRPC on loopback (client library -> server -> navmesh).
void BM_PlanPath_Grpc(benchmark::State& state) {
  Loopback& loop = Loopback::Get();
  static const std::string scene_id = [&] {
    auto info = loop.client->SetScene(samp::cli::ToSceneSpec(DemoRoom()));
    return info.ok() ? info.value().scene_id : std::string();
  }();
  const std::vector<Vec3> points = RandomFloorPoints(4096, 7);
  size_t errors = 0;
  TimedLoop(state, [&](size_t i) {
    const Vec3& a = points[i % 4096];
    const Vec3& b = points[(i * 7 + 1) % 4096];
    auto path = loop.client->PlanPath(scene_id, {a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()});
    if (!path.ok()) ++errors;
  });
  state.counters["errors"] = static_cast<double>(errors);
}
BENCHMARK(BM_PlanPath_Grpc)->Unit(benchmark::kMicrosecond)->UseRealTime();

// One interaction-grid query (2048 floats) relative to a moving character root.
void BM_InteractionGridQuery(benchmark::State& state) {
  static auto scene = samp::scene::Scene::Build(DemoInputs(), {});
  const samp::scene::InteractionGrid* grid = nullptr;
  for (const auto& obj : (*scene)->objects()) {
    if (obj.grid) {
      grid = &*obj.grid;
      break;
    }
  }
  if (grid == nullptr) {
    state.SkipWithError("no interactable object");
    return;
  }
  std::vector<float> out(samp::scene::InteractionGrid::kSize);
  const std::vector<Vec3> points = RandomFloorPoints(1024, 3);
  size_t i = 0;
  for (auto _ : state) {
    const auto frame =
        samp::geometry::YawTranslation(0.01f * static_cast<float>(i), points[i % 1024]);
    grid->Query(frame, absl::MakeSpan(out));
    benchmark::DoNotOptimize(out.data());
    ++i;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_InteractionGridQuery)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
