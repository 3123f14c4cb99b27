#include "server/motion_service.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "core/base/seeded_random.h"
#include "core/model/goal_net.h"
#include "core/motion/goals.h"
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

static_assert(kMaxGoalsLimit == model::GoalNetLimits::kMaxGoals,
              "config.h's bound on max_goals must be GoalNet's");

grpc::Status SessionNotFound(const std::string& session_id) {
  return grpc::Status(grpc::StatusCode::NOT_FOUND,
                      absl::StrCat("session_id: no session ", QuoteForError(session_id),
                                   " on this server (closed, expired after the server's "
                                   "--session_ttl_seconds without use, or never created here)"));
}

// The floor map's cells: the default size where the scene is small enough,
// coarser for a huge one rather than refusing it.
absl::StatusOr<std::unique_ptr<const motion::FloorMap>> BuildFloor(const scene::Scene& scene) {
  const geometry::Vec3 extent = scene.bounds().max - scene.bounds().min;
  float cell = motion::FloorMap::kDefaultCellSize;
  const double area = std::max(0.0f, extent.x()) * std::max(0.0f, extent.z());
  // A margin of two cells per axis for the rounding of the grid's edges.
  const double cells_wanted = area / (cell * cell) + 4.0 * (extent.x() + extent.z()) / cell;
  if (cells_wanted > 0.9 * motion::FloorMap::kMaxCells) {
    cell = static_cast<float>(std::sqrt(area / (0.8 * motion::FloorMap::kMaxCells)));
  }
  if (cell > 1.0f) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "scene bounds: %.0f x %.0f m is too large for the floor map", extent.x(), extent.z()));
  }
  return motion::FloorMap::Build(scene, cell);
}

struct BuiltScene {
  std::shared_ptr<StoredScene> stored;
  double scene_seconds = 0;
  double navmesh_seconds = 0;
};

// Between its stages a build asks `abandoned` whether anyone still waits
// for it; if not, it stops with CANCELLED naming the stage it got to.
absl::Status CheckWanted(const std::function<bool()>& abandoned, const char* stage) {
  if (!abandoned()) return absl::OkStatus();
  return absl::CancelledError(
      absl::StrCat("abandoned after ", stage, ": every caller cancelled or passed its deadline"));
}

absl::StatusOr<BuiltScene> Build(const std::string& id, const samp::v1::SetSceneRequest& request,
                                 const RequestLimits& limits,
                                 const std::function<bool()>& abandoned) {
  const absl::Time start = absl::Now();
  absl::StatusOr<SceneBuildInput> input = ToSceneBuildInput(request, limits);
  if (!input.ok()) return input.status();
  if (absl::Status s = CheckWanted(abandoned, "the mesh import"); !s.ok()) return s;
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
      scene::Scene::Build(std::move(input->objects), input->options);
  if (!scene.ok()) return scene.status();
  if (absl::Status s = CheckWanted(abandoned, "the scene stage"); !s.ok()) return s;
  const absl::Time scene_done = absl::Now();

  BuiltScene built;
  built.stored = std::make_shared<StoredScene>();
  built.stored->id = id;
  built.stored->scene = std::move(scene).value();
  nav::NavBuildOptions nav_options;
  nav_options.max_heightfield_cells = limits.max_nav_heightfield_cells;
  nav_options.max_spans = static_cast<double>(limits.max_nav_spans);
  nav_options.max_layer_work = static_cast<double>(limits.max_nav_layer_work);
  nav_options.max_seconds = limits.max_nav_build_seconds;
  built.stored->navmeshes =
      std::make_shared<nav::NavMeshSet>(nav::NavInputFromScene(*built.stored->scene), nav_options,
                                        limits.max_agent_variants, limits.max_nav_scene_columns);
  // The default agent's navmesh is built now, so that the common PlanPath
  // never waits for one.
  const nav::AgentParams default_agent;
  absl::StatusOr<std::shared_ptr<const nav::NavMesh>> navmesh =
      built.stored->navmeshes->Get(default_agent, abandoned);
  if (!navmesh.ok()) {
    return absl::Status(navmesh.status().code(),
                        absl::StrCat("navigation mesh: ", navmesh.status().message()));
  }
  built.stored->built_agents.Add(default_agent);
  if (absl::Status s = CheckWanted(abandoned, "the navmesh stage"); !s.ok()) return s;
  absl::StatusOr<std::unique_ptr<const motion::FloorMap>> floor = BuildFloor(*built.stored->scene);
  if (!floor.ok()) {
    return absl::Status(floor.status().code(),
                        absl::StrCat("floor map: ", floor.status().message()));
  }
  built.stored->floor = *std::move(floor);
  const absl::Time navmesh_done = absl::Now();
  built.scene_seconds = absl::ToDoubleSeconds(scene_done - start);
  built.navmesh_seconds = absl::ToDoubleSeconds(navmesh_done - scene_done);
  return built;
}

}  // namespace

MotionService::MotionService(const RequestLimits& limits, const Tenants* tenants, SceneStore* store,
                             WorkerPool* pool, SessionStore* sessions, FrameScheduler* scheduler,
                             ServerModels models, LogSink log)
    : limits_(limits),
      tenants_(tenants),
      store_(store),
      pool_(pool),
      sessions_(sessions),
      scheduler_(scheduler),
      models_(std::move(models)),
      log_(std::move(log)) {}

absl::StatusOr<std::string> MotionService::TenantOf(
    const grpc::CallbackServerContext& context) const {
  if (!tenants_->enabled()) return std::string();
  const auto& metadata = context.client_metadata();
  auto it = metadata.find(kAuthorizationKey);
  if (it == metadata.end()) return tenants_->Authenticate(nullptr);
  const std::string value(it->second.data(), it->second.size());
  return tenants_->Authenticate(&value);
}

std::shared_ptr<const StoredScene> MotionService::FindScene(const std::string& tenant,
                                                            const std::string& scene_id) {
  std::shared_ptr<const StoredScene> stored = store_->Get(scene_id);
  // Another tenant's scene id (learnt somehow) finds nothing: ids are
  // per tenant, and this check keeps them so.
  if (stored != nullptr && stored->tenant != tenant) return nullptr;
  return stored;
}

grpc::ServerUnaryReactor* MotionService::SetScene(grpc::CallbackServerContext* context,
                                                  const samp::v1::SetSceneRequest* request,
                                                  samp::v1::SetSceneResponse* response) {
  absl::StatusOr<std::string> tenant = TenantOf(*context);
  if (!tenant.ok()) return Finished(context, ToGrpcStatus(tenant.status()));
  if (absl::Status valid = ValidateSetSceneRequest(*request, limits_); !valid.ok()) {
    log_(absl::StrCat("SetScene rejected: ", valid.ToString()));
    return Finished(context, ToGrpcStatus(valid));
  }
  // Hashing is linear in the request bytes, like the parsing gRPC has already
  // done on this thread, and it lets a re-upload answer without queueing
  // behind scene builds on the pool.
  const std::string id = SceneIdFor(*request, *tenant);

  auto [reactor, deferred] = DeferredCall::Create(response);
  std::shared_ptr<DeferredCall> call = std::move(deferred);  // a lambda captures it
  {
    absl::MutexLock lock(&building_mu_);
    // Looked up under building_mu_: a build stores its scene before it leaves
    // building_, so a scene is always found in one of the two.
    if (std::shared_ptr<const StoredScene> stored = FindScene(*tenant, id)) {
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
  absl::Status queued = pool_->Submit(
      [this, id, tenant = *tenant, request, call] { BuildScene(id, tenant, request, call); });
  if (!queued.ok()) {
    log_(absl::StrCat("SetScene ", id, " not queued: ", queued.ToString()));
    FinishBuild(id, call, ToGrpcStatus(queued), nullptr);
  }
  return reactor;
}

void MotionService::BuildScene(const std::string& id, const std::string& tenant,
                               const samp::v1::SetSceneRequest* request,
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
  // Abandoned once neither this call nor any call waiting for the same
  // scene still wants it (cancelled, or past its deadline).
  auto abandoned = [this, &id, &call] {
    if (call->Wanted()) return false;
    absl::MutexLock lock(&building_mu_);
    auto it = building_.find(id);
    if (it == building_.end()) return true;
    for (const std::shared_ptr<DeferredCall>& waiter : it->second) {
      if (waiter->Wanted()) return false;
    }
    return true;
  };
  absl::StatusOr<BuiltScene> built = Build(id, *request, limits_, abandoned);
  if (built.status().code() == absl::StatusCode::kCancelled) {
    builds_abandoned_.fetch_add(1);
  }
  absl::Status status = built.status();
  std::shared_ptr<const StoredScene> stored;
  if (built.ok()) {
    built->stored->tenant = tenant;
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
  absl::StatusOr<std::string> tenant = TenantOf(*context);
  if (!tenant.ok()) return Finished(context, ToGrpcStatus(tenant.status()));
  absl::StatusOr<PathQuery> query = ToPathQuery(*request);
  if (!query.ok()) return Finished(context, ToGrpcStatus(query.status()));
  std::shared_ptr<const StoredScene> stored = FindScene(*tenant, request->scene_id());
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

absl::StatusOr<std::shared_ptr<const motion::World>> MotionService::WorldFor(
    const std::shared_ptr<const StoredScene>& stored, const nav::AgentParams& agent) {
  if (std::shared_ptr<const motion::World> world = stored->worlds.Find(agent)) return world;
  if (stored->floor == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat("scene_id: scene ", stored->id, " was stored without a floor map"));
  }
  absl::StatusOr<std::shared_ptr<const nav::NavMesh>> navmesh = stored->navmeshes->Get(agent);
  if (!navmesh.ok()) {
    return absl::Status(navmesh.status().code(),
                        absl::StrCat("agent: ", navmesh.status().message()));
  }
  if (!stored->built_agents.Contains(agent)) {
    stored->built_agents.Add(agent);
    // The scene grew by a navmesh: account for it (may evict others).
    store_->Resize(stored->id, MemoryBytesOf(*stored));
  }
  auto world = std::make_shared<motion::World>();
  world->scene = stored->scene;
  world->navmesh = *std::move(navmesh);
  world->floor = stored->floor;
  world->motion_net = models_.motion_net;
  world->goal_net = models_.goal_net;
  return stored->worlds.Add(agent, std::move(world));
}

absl::Status MotionService::NewSession(const std::string& tenant,
                                       const std::shared_ptr<const StoredScene>& stored,
                                       std::shared_ptr<const motion::World> world,
                                       const motion::CharacterOptions& options,
                                       samp::v1::CreateSessionResponse* response) {
  absl::StatusOr<std::unique_ptr<motion::Character>> character =
      motion::Character::Create(world, options);
  if (!character.ok()) return character.status();
  const geometry::Vec3 start = (*character)->current().root.translation();
  absl::StatusOr<std::shared_ptr<Session>> session =
      sessions_->Create(tenant, stored, std::move(world), *std::move(character));
  if (!session.ok()) return session.status();
  response->set_session_id((*session)->id());
  ToProto(start, response->mutable_start_position());
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* MotionService::CreateSession(
    grpc::CallbackServerContext* context, const samp::v1::CreateSessionRequest* request,
    samp::v1::CreateSessionResponse* response) {
  absl::StatusOr<std::string> tenant = TenantOf(*context);
  if (!tenant.ok()) return Finished(context, ToGrpcStatus(tenant.status()));
  absl::StatusOr<SessionStart> start = ToSessionStart(*request);
  if (!start.ok()) return Finished(context, ToGrpcStatus(start.status()));
  std::shared_ptr<const StoredScene> stored = FindScene(*tenant, request->scene_id());
  if (stored == nullptr) return Finished(context, NotFound(request->scene_id()));

  // With the agent's navmesh built, a world is a few pointers and a
  // character a few microseconds of set-up: no reason to queue behind scene
  // builds.
  if (stored->worlds.Find(start->agent) != nullptr || stored->built_agents.Contains(start->agent)) {
    absl::StatusOr<std::shared_ptr<const motion::World>> world = WorldFor(stored, start->agent);
    if (!world.ok()) return Finished(context, ToGrpcStatus(world.status()));
    absl::Status created = NewSession(*tenant, stored, *std::move(world), start->options, response);
    return Finished(context, ToGrpcStatus(created));
  }
  auto [reactor, deferred] = DeferredCall::Create(response);
  std::shared_ptr<DeferredCall> call = std::move(deferred);  // a lambda captures it
  absl::Status queued = pool_->Submit([this, tenant = *tenant, stored, s = *start, call] {
    if (!call->BeginWork()) return;
    absl::StatusOr<std::shared_ptr<const motion::World>> world = WorldFor(stored, s.agent);
    if (!world.ok()) {
      call->Finish(ToGrpcStatus(world.status()));
      return;
    }
    call->Finish(
        ToGrpcStatus(NewSession(tenant, stored, *std::move(world), s.options,
                                static_cast<samp::v1::CreateSessionResponse*>(call->response()))));
  });
  if (!queued.ok()) call->Finish(ToGrpcStatus(queued));
  return reactor;
}

grpc::ServerUnaryReactor* MotionService::CloseSession(
    grpc::CallbackServerContext* context, const samp::v1::CloseSessionRequest* request,
    samp::v1::CloseSessionResponse* /*response*/) {
  absl::StatusOr<std::string> tenant = TenantOf(*context);
  if (!tenant.ok()) return Finished(context, ToGrpcStatus(tenant.status()));
  if (request->session_id().empty()) {
    return Finished(context,
                    grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "session_id: must be set"));
  }
  if (!sessions_->Close(*tenant, request->session_id())) {
    return Finished(context, SessionNotFound(request->session_id()));
  }
  // A stream driving the session ends at the loop's next tick.
  scheduler_->Wake();
  return Finished(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* MotionService::SampleGoals(grpc::CallbackServerContext* context,
                                                     const samp::v1::SampleGoalsRequest* request,
                                                     samp::v1::SampleGoalsResponse* response) {
  absl::StatusOr<std::string> tenant = TenantOf(*context);
  if (!tenant.ok()) return Finished(context, ToGrpcStatus(tenant.status()));
  auto invalid = [&](const char* field, const std::string& what) {
    return Finished(
        context, grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, absl::StrCat(field, ": ", what)));
  };
  if (request->scene_id().empty()) return invalid("scene_id", "must be set");
  if (request->object_id().empty()) return invalid("object_id", "must be set");
  absl::StatusOr<clip::Action> action = ToInteractionAction(request->action(), "action");
  if (!action.ok()) return Finished(context, ToGrpcStatus(action.status()));
  const uint32_t max_goals = static_cast<uint32_t>(limits_.max_goals);
  if (request->count() == 0) {
    return invalid("count", absl::StrCat("must be in [1, ", max_goals, "], got 0"));
  }
  if (request->count() > max_goals) {
    return Finished(
        context, grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                              absl::StrCat("count: ", request->count(),
                                           " goals, more than the server's limit of ", max_goals)));
  }
  std::shared_ptr<const StoredScene> stored = FindScene(*tenant, request->scene_id());
  if (stored == nullptr) return Finished(context, NotFound(request->scene_id()));
  const scene::SceneObject* object = stored->scene->FindObject(request->object_id());
  if (object == nullptr) {
    return Finished(context, grpc::Status(grpc::StatusCode::NOT_FOUND,
                                          absl::StrCat("object_id: no object ",
                                                       QuoteForError(request->object_id()),
                                                       " in scene ", stored->id)));
  }
  // Runs here rather than on the pool, where it would queue behind scene
  // builds that take seconds: measured round trips on the demo sofa (2
  // cores) are 1.9 ms for 1 goal, 2.6 ms for 8 and 15 ms for the default
  // limit's 64 (about 0.2 ms a goal).
  base::SeededRandom random(request->seed());
  absl::StatusOr<std::vector<motion::InteractionGoal>> goals = motion::SampleInteractionGoals(
      *stored->scene, *object, *action, static_cast<int>(request->count()), *models_.goal_net,
      &random);
  if (!goals.ok()) return Finished(context, ToGrpcStatus(goals.status()));
  for (const motion::InteractionGoal& goal : *goals) {
    samp::v1::Goal* out = response->add_goals();
    ToProto(goal.position, out->mutable_position());
    ToProto(goal.forward, out->mutable_forward());
  }
  return Finished(context, grpc::Status::OK);
}

namespace {

// A StepFrames call answered with an error before any message.
class RefusedStream final : public grpc::ServerWriteReactor<samp::v1::StepFramesResponse> {
 public:
  explicit RefusedStream(const grpc::Status& status) { Finish(status); }
  void OnDone() override { delete this; }
};

absl::StatusOr<uint32_t> ToFrameBudget(uint32_t budget, uint32_t limit) {
  constexpr uint32_t kLargestPlausible = 0x7fffffffu;
  if (budget == 0 || budget > kLargestPlausible) {
    return absl::InvalidArgumentError(
        absl::StrCat("frame_budget: must be in [1, ", limit, "], got ", budget,
                     budget > kLargestPlausible ? " (a negative number sent as unsigned?)" : ""));
  }
  if (budget > limit) {
    return absl::ResourceExhaustedError(
        absl::StrCat("frame_budget: ", budget, " frames, more than the server's limit of ", limit,
                     " (--max_frame_budget); ask for the rest with another StepFrames"));
  }
  return budget;
}

}  // namespace

grpc::ServerWriteReactor<samp::v1::StepFramesResponse>* MotionService::StepFrames(
    grpc::CallbackServerContext* context, const samp::v1::StepFramesRequest* request) {
  auto refuse = [](const absl::Status& status) { return new RefusedStream(ToGrpcStatus(status)); };
  absl::StatusOr<std::string> tenant = TenantOf(*context);
  if (!tenant.ok()) return refuse(tenant.status());
  if (request->session_id().empty()) {
    return refuse(absl::InvalidArgumentError("session_id: must be set"));
  }
  StreamRequest stream;
  stream.context = context;
  stream.connection = context->peer();
  stream.tenant = *tenant;
  absl::StatusOr<uint32_t> budget =
      ToFrameBudget(request->frame_budget(), limits_.max_frame_budget);
  if (!budget.ok()) return refuse(budget.status());
  stream.frame_budget = *budget;
  switch (request->pacing()) {
    case samp::v1::PACING_UNSPECIFIED:
    case samp::v1::PACING_REAL_TIME:
      stream.real_time = true;
      break;
    case samp::v1::PACING_AS_FAST_AS_POSSIBLE:
      stream.real_time = false;
      break;
    default:
      return refuse(absl::InvalidArgumentError(
          absl::StrCat("pacing: unknown value ", static_cast<int>(request->pacing()))));
  }
  if (request->has_command()) {
    absl::StatusOr<motion::Command> command = ToMotionCommand(request->command());
    if (!command.ok()) return refuse(command.status());
    stream.command = *std::move(command);
  }
  stream.session = sessions_->Get(*tenant, request->session_id());
  if (stream.session == nullptr) return new RefusedStream(SessionNotFound(request->session_id()));
  return scheduler_->Start(std::move(stream));
}

}  // namespace samp::server
