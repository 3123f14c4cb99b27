// samp.v1.MotionService over gRPC's callback API. Thin: decode and validate
// on the RPC thread, do heavy work (mesh import, scene and navmesh builds) on
// the worker pool, encode, finish. StepFrames streams are run by the
// FrameScheduler (server/frame_scheduler.h); docs/sessions.md describes the
// session RPCs.
#ifndef SAMP_SERVER_MOTION_SERVICE_H_
#define SAMP_SERVER_MOTION_SERVICE_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "samp/v1/samp.grpc.pb.h"
#include "server/config.h"
#include "server/deferred_call.h"
#include "server/frame_scheduler.h"
#include "server/models.h"
#include "server/scene_store.h"
#include "server/session_store.h"
#include "server/tenants.h"
#include "server/worker_pool.h"

namespace samp::server {

class MotionService final : public samp::v1::MotionService::CallbackService {
 public:
  // Receives one line per SetScene (no newline). Called from any thread.
  using LogSink = std::function<void(const std::string& line)>;

  // Everything it points to must outlive the service, and the pool must be
  // drained (WorkerPool::Shutdown) before the service is destroyed: its tasks
  // call back into the service. `models` must be non-null.
  // With tenants->enabled(), every call must carry a tenant's token
  // (UNAUTHENTICATED otherwise) and sees only that tenant's scenes and
  // sessions.
  MotionService(const RequestLimits& limits, const Tenants* tenants, SceneStore* store,
                WorkerPool* pool, SessionStore* sessions, FrameScheduler* scheduler,
                ServerModels models, LogSink log);

  grpc::ServerUnaryReactor* SetScene(grpc::CallbackServerContext* context,
                                     const samp::v1::SetSceneRequest* request,
                                     samp::v1::SetSceneResponse* response) override;
  grpc::ServerUnaryReactor* PlanPath(grpc::CallbackServerContext* context,
                                     const samp::v1::PlanPathRequest* request,
                                     samp::v1::PlanPathResponse* response) override;
  grpc::ServerUnaryReactor* CreateSession(grpc::CallbackServerContext* context,
                                          const samp::v1::CreateSessionRequest* request,
                                          samp::v1::CreateSessionResponse* response) override;
  grpc::ServerUnaryReactor* CloseSession(grpc::CallbackServerContext* context,
                                         const samp::v1::CloseSessionRequest* request,
                                         samp::v1::CloseSessionResponse* response) override;
  grpc::ServerUnaryReactor* SampleGoals(grpc::CallbackServerContext* context,
                                        const samp::v1::SampleGoalsRequest* request,
                                        samp::v1::SampleGoalsResponse* response) override;
  grpc::ServerWriteReactor<samp::v1::StepFramesResponse>* StepFrames(
      grpc::CallbackServerContext* context, const samp::v1::StepFramesRequest* request) override;

  // Scene builds stopped between stages because every caller had gone.
  uint64_t builds_abandoned() const { return builds_abandoned_.load(); }

 private:
  // The tenant the call's token names ("" without tenants). Errors:
  // Unauthenticated.
  absl::StatusOr<std::string> TenantOf(const grpc::CallbackServerContext& context) const;
  // `tenant`'s stored scene `scene_id`; nullptr if absent or another's.
  std::shared_ptr<const StoredScene> FindScene(const std::string& tenant,
                                               const std::string& scene_id);
  // The shared world of `stored`'s characters of this agent size, built (and
  // cached in the scene) if needed: building a navmesh for a new agent size
  // takes milliseconds to seconds, so only the pool calls it then.
  absl::StatusOr<std::shared_ptr<const motion::World>> WorldFor(
      const std::shared_ptr<const StoredScene>& stored, const nav::AgentParams& agent);
  // A character at `options` in `world`, stored as a new session; fills
  // the response (its id and where the character stands).
  absl::Status NewSession(const std::string& tenant,
                          const std::shared_ptr<const StoredScene>& stored,
                          std::shared_ptr<const motion::World> world,
                          const motion::CharacterOptions& options,
                          samp::v1::CreateSessionResponse* response);

  // Runs on the pool: import, repair, voxelise, build the default navmesh,
  // store, then answer the builder and every call waiting for the same id.
  void BuildScene(const std::string& id, const std::string& tenant,
                  const samp::v1::SetSceneRequest* request,
                  const std::shared_ptr<DeferredCall>& call);
  // Finishes the builder and the waiters of `id`.
  void FinishBuild(const std::string& id, const std::shared_ptr<DeferredCall>& builder,
                   const grpc::Status& status, samp::v1::SetSceneResponse* response);

  const RequestLimits limits_;
  const Tenants* const tenants_;
  SceneStore* const store_;
  WorkerPool* const pool_;
  SessionStore* const sessions_;
  FrameScheduler* const scheduler_;
  const ServerModels models_;
  const LogSink log_;
  std::atomic<uint64_t> builds_abandoned_{0};

  // Scenes being built, by id, with the calls that asked for the same scene
  // meanwhile: they share the one build instead of repeating it.
  absl::Mutex building_mu_;
  std::unordered_map<std::string, std::vector<std::shared_ptr<DeferredCall>>> building_
      ABSL_GUARDED_BY(building_mu_);
};

}  // namespace samp::server

#endif  // SAMP_SERVER_MOTION_SERVICE_H_
