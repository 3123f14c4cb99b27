// The edge between the wire types (samp.v1) and core: decoding with
// validation, encoding, and the one place absl::Status becomes grpc::Status.
//
// Every error names the request field it is about with its full path, e.g.
// "objects[2].mesh.file.data: <what the importer said>" or
// "objects[0].transform.scale.y: must be > 0, got 0". Malformed input is
// InvalidArgument; input over a RequestLimits bound is ResourceExhausted.
#ifndef SAMP_SERVER_CONVERT_H_
#define SAMP_SERVER_CONVERT_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/base/quote.h"
#include "core/geometry/geometry.h"
#include "core/motion/character.h"
#include "core/nav/navmesh.h"
#include "core/scene/mesh_import.h"
#include "core/scene/scene.h"
#include "grpcpp/support/status.h"
#include "samp/v1/samp.pb.h"
#include "server/config.h"

namespace samp::server {

// ---- proto -> core ---------------------------------------------------------

// A finite point. `path` names the field ("start").
absl::StatusOr<geometry::Vec3> ToPoint(const samp::v1::Vec3& v, absl::string_view path);

// InvalidArgument for OBJECT_CATEGORY_UNSPECIFIED and values outside the enum.
absl::StatusOr<scene::ObjectCategory> ToCategory(samp::v1::ObjectCategory category,
                                                 absl::string_view path);

// An object's placement: translation and rotation into `pose` (an all-zero
// quaternion is the identity, others are normalised), per-axis scale into
// `scale` (all zero means 1, otherwise each component must be > 0).
struct Placement {
  geometry::Rigid pose = geometry::Rigid::Identity();
  geometry::Vec3 scale = geometry::Vec3::Ones();
};
absl::StatusOr<Placement> ToPlacement(const samp::v1::Transform& transform, absl::string_view path);

// The importer's limits for one object's mesh.
scene::ImportLimits ToImportLimits(const RequestLimits& limits);

// Every check of a SetScene request that needs no mesh parsing: object count,
// ids (format, uniqueness), categories, transforms, mesh sources, formats,
// unit scales, up axes, array shapes, file sizes, inline triangle counts
// (per object and in total), the occupancy cell size. Cheap (linear in the
// number of objects, not in mesh sizes), so it runs on the RPC thread.
absl::Status ValidateSetSceneRequest(const samp::v1::SetSceneRequest& request,
                                     const RequestLimits& limits);

// What scene::Scene::Build takes.
struct SceneBuildInput {
  std::vector<scene::ObjectInput> objects;
  scene::SceneBuildOptions options;
};

// Validates like ValidateSetSceneRequest, then imports every mesh (inline
// arrays or file bytes) and places it in object-local coordinates
// (scene::LocalFromFile). Cost is linear in the mesh sizes: run it on the
// worker pool.
absl::StatusOr<SceneBuildInput> ToSceneBuildInput(const samp::v1::SetSceneRequest& request,
                                                  const RequestLimits& limits);

// The navmesh work of a scene, estimated from its objects' placed vertices
// before anything is built (the scene stage of a large upload takes
// seconds): the heightfield of the default agent's navmesh, which SetScene
// builds, must fit limits.max_nav_heightfield_cells and
// limits.max_nav_scene_columns (its columns count towards the latter, like
// those of every agent size built later: nav::NavMeshSet). Linear in the
// vertices. Error ResourceExhausted naming the extent, the columns, the
// limit and what to reduce.
absl::Status CheckNavWork(const std::vector<scene::ObjectInput>& objects,
                          const RequestLimits& limits);

// Unset fields take the defaults (radius 0.25 m, height 1.8 m); the result is
// validated with nav::ValidateAgent (errors name "agent.radius", ...).
absl::StatusOr<nav::AgentParams> ToAgent(const samp::v1::Agent& agent);

// The PlanPath request decoded: scene id present, start and goal finite,
// agent valid. Errors name "scene_id", "start.x", "goal.z", "agent.height".
struct PathQuery {
  geometry::Vec3 start;
  geometry::Vec3 goal;
  nav::AgentParams agent;
};
absl::StatusOr<PathQuery> ToPathQuery(const samp::v1::PlanPathRequest& request);

// The Detour limits a PlanPath runs under.
nav::PathLimits ToPathLimits(const RequestLimits& limits);

// The CreateSession request decoded (the scene is looked up by the caller).
// Errors name "scene_id", "start_position.x", "start_heading",
// "latent_sigma", "agent.radius", ...
struct SessionStart {
  motion::CharacterOptions options;
  nav::AgentParams agent;
};
absl::StatusOr<SessionStart> ToSessionStart(const samp::v1::CreateSessionRequest& request);

// ACTION_SIT or ACTION_LIE_DOWN; anything else is InvalidArgument naming
// `path`.
absl::StatusOr<clip::Action> ToInteractionAction(samp::v1::Action action, absl::string_view path);

// A command for motion::Character::SetCommand. Errors name the field under
// "command." ("command.go_to.target.x: must be finite, got nan",
// "command.interact.action: ...", "command.time_budget: ..."); a command
// message without a kind is InvalidArgument too (leave the whole command
// unset to go on with the current one).
absl::StatusOr<motion::Command> ToMotionCommand(const samp::v1::Command& command);

// Puts "command." in front of a motion::Character::SetCommand error, whose
// field names are relative to the command.
absl::Status WithCommandPath(const absl::Status& status);

// ---- core -> proto ---------------------------------------------------------

void ToProto(const geometry::Vec3& v, samp::v1::Vec3* out);

// Repairs, triangle count, bounds and interactable objects of a built scene
// (not scene_id, already_present or build_seconds).
void ToProto(const scene::Scene& scene, samp::v1::SetSceneResponse* out);

void ToProto(const nav::Path& path, samp::v1::PlanPathResponse* out);

void ToProto(const geometry::Quat& q, samp::v1::Quaternion* out);
samp::v1::Phase ToProto(motion::Phase phase);
samp::v1::Action ToProto(clip::Action action);
// Joint names, parents (-1 for the root) and rest offsets, skeleton order.
void ToProto(const skeleton::Skeleton& skeleton, samp::v1::Skeleton* out);
void ToProto(const motion::TaskPlan& plan, samp::v1::TaskPlan* out);
// Every field of the frame, global positions included. Clears `out` first
// but keeps its repeated fields' memory (the scheduler reuses one message
// per stream).
void ToProto(const motion::CharacterFrame& frame, samp::v1::Frame* out);

// ---- status ----------------------------------------------------------------

// absl and gRPC share the canonical code numbering; the message is kept,
// bounded and with control bytes escaped (core/base/quote.h BoundedLine):
// the last guard against client bytes that an error quotes whole.
grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace samp::server

#endif  // SAMP_SERVER_CONVERT_H_
