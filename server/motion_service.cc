#include "server/motion_service.h"

#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"
#include "server/convert.h"

namespace samp::server {
namespace {

grpc::ServerUnaryReactor* Finished(grpc::CallbackServerContext* context,
                                   const grpc::Status& status) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(status);
  return reactor;
}

grpc::Status NotFound(const std::string& scene_id) {
  return grpc::Status(grpc::StatusCode::NOT_FOUND,
                      absl::StrCat("scene_id: no scene ", QuoteForError(scene_id),
                                   " on this server (never uploaded, or evicted to free "
                                   "memory); upload it again with SetScene"));
}

// What SetScene answers for a stored scene, except build_seconds.
void FillSceneResponse(const StoredScene& stored, bool already_present,
                       samp::v1::SetSceneResponse* response) {
  response->Clear();
  response->set_scene_id(stored.id);
  response->set_already_present(already_present);
  ToProto(*stored.scene, response);
}

struct BuiltScene {
  std::shared_ptr<StoredScene> stored;
  double scene_seconds = 0;
  double navmesh_seconds = 0;
};

absl::StatusOr<BuiltScene> Build(const std::string& id, const samp::v1::SetSceneRequest& request,
                                 const RequestLimits& limits) {
  const absl::Time start = absl::Now();
  absl::StatusOr<SceneBuildInput> input = ToSceneBuildInput(request, limits);
  if (!input.ok()) return input.status();
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
      scene::Scene::Build(std::move(input->objects), input->options);
  if (!scene.ok()) return scene.status();
  const absl::Time scene_done = absl::Now();

  BuiltScene built;
  built.stored = std::make_shared<StoredScene>();
  built.stored->id = id;
  built.stored->scene = std::move(scene).value();
  nav::NavBuildOptions nav_options;
  nav_options.max_heightfield_cells = limits.max_nav_heightfield_cells;
  built.stored->navmeshes = std::make_shared<nav::NavMeshSet>(
      nav::NavInputFromScene(*built.stored->scene), nav_options, limits.max_agent_variants);
  // The default agent's navmesh is built now, so that the common PlanPath
  // never waits for one.
  const nav::AgentParams default_agent;
  absl::StatusOr<std::shared_ptr<const nav::NavMesh>> navmesh =
      built.stored->navmeshes->Get(default_agent);
  if (!navmesh.ok()) {
    return absl::Status(navmesh.status().code(),
                        absl::StrCat("navigation mesh: ", navmesh.status().message()));
  }
  built.stored->built_agents.Add(default_agent);
  const absl::Time navmesh_done = absl::Now();
  built.scene_seconds = absl::ToDoubleSeconds(scene_done - start);
  built.navmesh_seconds = absl::ToDoubleSeconds(navmesh_done - scene_done);
  return built;
}

}  // namespace

MotionService::MotionService(const RequestLimits& limits, SceneStore* store, WorkerPool* pool,
                             LogSink log)
    : limits_(limits), store_(store), pool_(pool), log_(std::move(log)) {}

grpc::ServerUnaryReactor* MotionService::SetScene(grpc::CallbackServerContext* context,
                                                  const samp::v1::SetSceneRequest* request,
                                                  samp::v1::SetSceneResponse* response) {
  if (absl::Status valid = ValidateSetSceneRequest(*request, limits_); !valid.ok()) {
    log_(absl::StrCat("SetScene rejected: ", valid.ToString()));
    return Finished(context, ToGrpcStatus(valid));
  }
  // Hashing is linear in the request bytes, like the parsing gRPC has already
  // done on this thread, and it lets a re-upload answer without queueing
  // behind scene builds on the pool.
  const std::string id = SceneIdFor(*request);

  auto [reactor, deferred] = DeferredCall::Create(response);
  std::shared_ptr<DeferredCall> call = std::move(deferred);  // a lambda captures it
  {
    absl::MutexLock lock(&building_mu_);
    // Looked up under building_mu_: a build stores its scene before it leaves
    // building_, so a scene is always found in one of the two.
    if (std::shared_ptr<const StoredScene> stored = store_->Get(id)) {
      FillSceneResponse(*stored, /*already_present=*/true, response);
      log_(absl::StrCat("SetScene ", id, ": already present"));
      call->Finish(grpc::Status::OK);
      return reactor;
    }
    auto [waiting, first] = building_.try_emplace(id);
    if (!first) {
      waiting->second.push_back(call);
      return reactor;
    }
  }
  absl::Status queued = pool_->Submit([this, id, request, call] { BuildScene(id, request, call); });
  if (!queued.ok()) {
    log_(absl::StrCat("SetScene ", id, " not queued: ", queued.ToString()));
    FinishBuild(id, call, ToGrpcStatus(queued), nullptr);
  }
  return reactor;
}

void MotionService::BuildScene(const std::string& id, const samp::v1::SetSceneRequest* request,
                               const std::shared_ptr<DeferredCall>& call) {
  if (!call->BeginWork()) {
    // Cancelled while queued: `request` is gone with its call.
    FinishBuild(id, nullptr,
                grpc::Status(grpc::StatusCode::ABORTED,
                             "the identical SetScene this call was waiting for was cancelled; "
                             "retry"),
                nullptr);
    return;
  }
  const absl::Time start = absl::Now();
  absl::StatusOr<BuiltScene> built = Build(id, *request, limits_);
  absl::Status status = built.status();
  std::shared_ptr<const StoredScene> stored;
  if (built.ok()) {
    absl::StatusOr<std::shared_ptr<const StoredScene>> inserted =
        store_->Insert(built->stored, MemoryBytesOf(*built->stored));
    status = inserted.status();
    if (inserted.ok()) stored = *std::move(inserted);
  }
  const double seconds = absl::ToDoubleSeconds(absl::Now() - start);
  if (!status.ok()) {
    log_(absl::StrFormat("SetScene %s failed after %.1f ms: %s", id, 1e3 * seconds,
                         status.ToString()));
    FinishBuild(id, call, ToGrpcStatus(status), nullptr);
    return;
  }
  auto* response = static_cast<samp::v1::SetSceneResponse*>(call->response());
  FillSceneResponse(*stored, /*already_present=*/false, response);
  response->set_build_seconds(seconds);
  log_(absl::StrFormat(
      "SetScene %s: %d objects, %u triangles, built in %.1f ms (scene %.1f ms, navmesh %.1f ms), "
      "%zu bytes; store %zu/%zu bytes, %zu scenes",
      id, request->objects_size(), response->triangle_count(), 1e3 * seconds,
      1e3 * built->scene_seconds, 1e3 * built->navmesh_seconds, MemoryBytesOf(*stored),
      store_->used_bytes(), store_->capacity_bytes(), store_->size()));
  FinishBuild(id, call, grpc::Status::OK, response);
}

void MotionService::FinishBuild(const std::string& id, const std::shared_ptr<DeferredCall>& builder,
                                const grpc::Status& status, samp::v1::SetSceneResponse* response) {
  std::vector<std::shared_ptr<DeferredCall>> waiters;
  {
    absl::MutexLock lock(&building_mu_);
    auto it = building_.find(id);
    if (it != building_.end()) {
      waiters = std::move(it->second);
      building_.erase(it);
    }
  }
  // Waiters caused no build of their own.
  samp::v1::SetSceneResponse shared;
  if (response != nullptr) {
    shared = *response;
    shared.set_already_present(true);
    shared.set_build_seconds(0);
  }
  if (builder != nullptr) builder->Finish(status);
  for (const std::shared_ptr<DeferredCall>& waiter : waiters) {
    waiter->Finish(status, response != nullptr ? &shared : nullptr);
  }
}

grpc::ServerUnaryReactor* MotionService::PlanPath(grpc::CallbackServerContext* context,
                                                  const samp::v1::PlanPathRequest* request,
                                                  samp::v1::PlanPathResponse* response) {
  absl::StatusOr<PathQuery> query = ToPathQuery(*request);
  if (!query.ok()) return Finished(context, ToGrpcStatus(query.status()));
  std::shared_ptr<const StoredScene> stored = store_->Get(request->scene_id());
  if (stored == nullptr) return Finished(context, NotFound(request->scene_id()));

  const nav::PathLimits path_limits = ToPathLimits(limits_);
  // Sets *navmesh_built once the agent's navmesh exists (built now or before).
  auto plan = [path_limits](const StoredScene& scene, const PathQuery& q,
                            samp::v1::PlanPathResponse* out, bool* navmesh_built) -> absl::Status {
    absl::StatusOr<std::shared_ptr<const nav::NavMesh>> navmesh = scene.navmeshes->Get(q.agent);
    if (!navmesh.ok()) {
      return absl::Status(navmesh.status().code(),
                          absl::StrCat("agent: ", navmesh.status().message()));
    }
    *navmesh_built = true;
    absl::StatusOr<nav::Path> path = (*navmesh)->FindPath(q.start, q.goal, path_limits);
    if (!path.ok()) return path.status();
    ToProto(*path, out);
    return absl::OkStatus();
  };

  // With the agent's navmesh built, a query is a bounded Detour search, lost
  // in the noise of the ~85 us loopback round trip, and it must not queue
  // behind scene builds, which hold the pool for up to seconds. So it runs
  // here. Measured (2 cores, BoxRoomWithEnclosure, 2 clients uploading
  // scenes meanwhile): inline median 73-112 us, p99 0.3-4 ms; the same query
  // routed through the pool median 1.4-2.0 ms, p99 28-58 ms.
  if (stored->built_agents.Contains(query->agent)) {
    bool navmesh_built = false;
    return Finished(context, ToGrpcStatus(plan(*stored, *query, response, &navmesh_built)));
  }
  // A new agent size first builds a navmesh (milliseconds to seconds): that is
  // the pool's work.
  auto [reactor, deferred] = DeferredCall::Create(response);
  std::shared_ptr<DeferredCall> call = std::move(deferred);  // a lambda captures it
  absl::Status queued = pool_->Submit([this, stored, q = *query, call, plan] {
    if (!call->BeginWork()) return;
    auto* out = static_cast<samp::v1::PlanPathResponse*>(call->response());
    bool navmesh_built = false;
    const absl::Status status = plan(*stored, q, out, &navmesh_built);
    if (navmesh_built) {
      stored->built_agents.Add(q.agent);
      // The scene grew by a navmesh: account for it (may evict others).
      store_->Resize(stored->id, MemoryBytesOf(*stored));
    }
    call->Finish(ToGrpcStatus(status));
  });
  if (!queued.ok()) call->Finish(ToGrpcStatus(queued));
  return reactor;
}

}  // namespace samp::server
