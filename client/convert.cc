#include "convert.h"

#include <type_traits>
#include <variant>

namespace samp::client::internal {
namespace {

v1::ObjectCategory ToProto(ObjectCategory category) {
  switch (category) {
    case ObjectCategory::kFloor:
      return v1::OBJECT_CATEGORY_FLOOR;
    case ObjectCategory::kWall:
      return v1::OBJECT_CATEGORY_WALL;
    case ObjectCategory::kObstacle:
      return v1::OBJECT_CATEGORY_OBSTACLE;
    case ObjectCategory::kChair:
      return v1::OBJECT_CATEGORY_CHAIR;
    case ObjectCategory::kArmchair:
      return v1::OBJECT_CATEGORY_ARMCHAIR;
    case ObjectCategory::kStool:
      return v1::OBJECT_CATEGORY_STOOL;
    case ObjectCategory::kBench:
      return v1::OBJECT_CATEGORY_BENCH;
    case ObjectCategory::kSofa:
      return v1::OBJECT_CATEGORY_SOFA;
    case ObjectCategory::kLShapedSofa:
      return v1::OBJECT_CATEGORY_L_SHAPED_SOFA;
    case ObjectCategory::kBed:
      return v1::OBJECT_CATEGORY_BED;
    case ObjectCategory::kTable:
      return v1::OBJECT_CATEGORY_TABLE;
  }
  // A value cast from outside the enum: let the server reject it by name
  // rather than guessing a category here.
  return v1::OBJECT_CATEGORY_UNSPECIFIED;
}

v1::MeshFormat ToProto(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj:
      return v1::MESH_FORMAT_OBJ;
    case MeshFormat::kPly:
      return v1::MESH_FORMAT_PLY;
    case MeshFormat::kOff:
      return v1::MESH_FORMAT_OFF;
    case MeshFormat::kGlb:
      return v1::MESH_FORMAT_GLB;
  }
  return v1::MESH_FORMAT_UNSPECIFIED;
}

v1::UpAxis ToProto(UpAxis up) { return up == UpAxis::kZ ? v1::UP_AXIS_Z : v1::UP_AXIS_Y; }

void ToProto(const Vec3& v, v1::Vec3* out) {
  out->set_x(v.x);
  out->set_y(v.y);
  out->set_z(v.z);
}

Vec3 FromProto(const v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }

Quaternion FromProto(const v1::Quaternion& q) { return {q.x(), q.y(), q.z(), q.w()}; }

v1::Action ToProto(Action action) {
  switch (action) {
    case Action::kIdle:
      return v1::ACTION_IDLE;
    case Action::kWalk:
      return v1::ACTION_WALK;
    case Action::kRun:
      return v1::ACTION_RUN;
    case Action::kSit:
      return v1::ACTION_SIT;
    case Action::kLieDown:
      return v1::ACTION_LIE_DOWN;
  }
  return v1::ACTION_UNSPECIFIED;
}

Action FromProto(v1::Action action) {
  switch (action) {
    case v1::ACTION_WALK:
      return Action::kWalk;
    case v1::ACTION_RUN:
      return Action::kRun;
    case v1::ACTION_SIT:
      return Action::kSit;
    case v1::ACTION_LIE_DOWN:
      return Action::kLieDown;
    default:
      return Action::kIdle;
  }
}

Phase FromProto(v1::Phase phase) {
  switch (phase) {
    case v1::PHASE_IDLE:
      return Phase::kIdle;
    case v1::PHASE_NAVIGATING:
      return Phase::kNavigating;
    case v1::PHASE_APPROACHING:
      return Phase::kApproaching;
    case v1::PHASE_SITTING_DOWN:
      return Phase::kSittingDown;
    case v1::PHASE_SEATED:
      return Phase::kSeated;
    case v1::PHASE_LYING_DOWN:
      return Phase::kLyingDown;
    case v1::PHASE_LYING:
      return Phase::kLying;
    case v1::PHASE_STANDING_UP:
      return Phase::kStandingUp;
    case v1::PHASE_LOCOMOTING:
      return Phase::kLocomoting;
    default:
      return Phase::kUnspecified;
  }
}

EndReason FromProto(v1::EndReason reason) {
  switch (reason) {
    case v1::END_REASON_BUDGET_EXHAUSTED:
      return EndReason::kBudgetExhausted;
    case v1::END_REASON_TASK_REACHED:
      return EndReason::kTaskReached;
    case v1::END_REASON_TASK_FAILED:
      return EndReason::kTaskFailed;
    case v1::END_REASON_SESSION_CLOSED:
      return EndReason::kSessionClosed;
    default:
      return EndReason::kUnspecified;
  }
}

void ToProto(const Goal& goal, v1::Goal* out) {
  ToProto(goal.position, out->mutable_position());
  ToProto(goal.forward, out->mutable_forward());
}

Goal FromProto(const v1::Goal& goal) {
  return {FromProto(goal.position()), FromProto(goal.forward())};
}

void ToProto(const ObjectSpec& object, v1::SceneObject* out) {
  out->set_id(object.id);
  out->set_category(ToProto(object.category));
  v1::Transform* transform = out->mutable_transform();
  ToProto(object.translation, transform->mutable_translation());
  v1::Quaternion* rotation = transform->mutable_rotation();
  rotation->set_x(object.rotation.x);
  rotation->set_y(object.rotation.y);
  rotation->set_z(object.rotation.z);
  rotation->set_w(object.rotation.w);
  ToProto(object.scale, transform->mutable_scale());

  v1::Mesh* mesh = out->mutable_mesh();
  mesh->set_unit_scale(object.unit_scale);
  mesh->set_up_axis(ToProto(object.up_axis));
  std::visit(
      [mesh](const auto& source) {
        using T = std::decay_t<decltype(source)>;
        if constexpr (std::is_same_v<T, TriangleArrays>) {
          v1::TriangleArrays* triangles = mesh->mutable_triangles();
          triangles->mutable_positions()->Assign(source.positions.begin(), source.positions.end());
          triangles->mutable_indices()->Assign(source.indices.begin(), source.indices.end());
        } else {
          v1::MeshFile* file = mesh->mutable_file();
          file->set_format(ToProto(source.format));
          file->set_data(source.data);
        }
      },
      object.mesh);
}

}  // namespace

void ToProto(const SceneSpec& scene, v1::SetSceneRequest* request) {
  request->Clear();
  request->mutable_objects()->Reserve(static_cast<int>(scene.objects.size()));
  for (const ObjectSpec& object : scene.objects) ToProto(object, request->add_objects());
  request->set_occupancy_cell_size(scene.occupancy_cell_size);
}

void ToProto(const std::string& scene_id, const Vec3& start, const Vec3& goal, const Agent& agent,
             v1::PlanPathRequest* request) {
  request->Clear();
  request->set_scene_id(scene_id);
  ToProto(start, request->mutable_start());
  ToProto(goal, request->mutable_goal());
  request->mutable_agent()->set_radius(agent.radius);
  request->mutable_agent()->set_height(agent.height);
}

void ToProto(const std::string& scene_id, const SessionOptions& options,
             v1::CreateSessionRequest* request) {
  request->Clear();
  request->set_scene_id(scene_id);
  ToProto(options.start_position, request->mutable_start_position());
  request->set_start_heading(options.start_heading);
  request->set_seed(options.seed);
  if (options.latent_sigma) request->set_latent_sigma(*options.latent_sigma);
  request->mutable_agent()->set_radius(options.agent.radius);
  request->mutable_agent()->set_height(options.agent.height);
}

void ToProto(const std::string& scene_id, const std::string& object_id, Action action,
             uint32_t count, uint64_t seed, v1::SampleGoalsRequest* request) {
  request->Clear();
  request->set_scene_id(scene_id);
  request->set_object_id(object_id);
  request->set_action(ToProto(action));
  request->set_count(count);
  request->set_seed(seed);
}

void ToProto(const std::string& session_id, const Command& command, uint32_t frame_budget,
             Pacing pacing, v1::StepFramesRequest* request) {
  request->Clear();
  request->set_session_id(session_id);
  request->set_frame_budget(frame_budget);
  request->set_pacing(pacing == Pacing::kAsFastAsPossible ? v1::PACING_AS_FAST_AS_POSSIBLE
                                                          : v1::PACING_REAL_TIME);
  if (std::holds_alternative<Continue>(command.kind)) return;
  v1::Command* out = request->mutable_command();
  out->set_time_budget(command.time_budget_seconds);
  std::visit(
      [out](const auto& kind) {
        using T = std::decay_t<decltype(kind)>;
        if constexpr (std::is_same_v<T, Idle>) {
          out->mutable_idle();
        } else if constexpr (std::is_same_v<T, Locomote>) {
          v1::Command::Locomote* locomote = out->mutable_locomote();
          ToProto(kind.direction, locomote->mutable_direction());
          locomote->set_speed(kind.speed);
          locomote->set_run(kind.run);
        } else if constexpr (std::is_same_v<T, GoTo>) {
          ToProto(kind.target, out->mutable_go_to()->mutable_target());
          out->mutable_go_to()->set_run(kind.run);
        } else if constexpr (std::is_same_v<T, Interact>) {
          v1::Command::Interact* interact = out->mutable_interact();
          interact->set_object_id(kind.object_id);
          interact->set_action(ToProto(kind.action));
          if (kind.goal) ToProto(*kind.goal, interact->mutable_goal());
          v1::Command::ReachTolerance* tolerance = interact->mutable_tolerance();
          tolerance->set_position(kind.tolerance.position);
          tolerance->set_facing_degrees(kind.tolerance.facing_degrees);
          tolerance->set_penetration(kind.tolerance.penetration);
        } else if constexpr (std::is_same_v<T, StandUp>) {
          out->mutable_stand_up();
        }
      },
      command.kind);
}

SceneInfo FromProto(const v1::SetSceneResponse& response) {
  SceneInfo info;
  info.scene_id = response.scene_id();
  info.already_present = response.already_present();
  info.repairs.reserve(response.repairs_size());
  for (const v1::RepairReport& r : response.repairs()) {
    RepairReport& report = info.repairs.emplace_back();
    report.object_id = r.object_id();
    report.input_triangles = r.input_triangles();
    report.output_triangles = r.output_triangles();
    report.merged_vertices = r.merged_vertices();
    report.degenerate_faces = r.degenerate_faces();
    report.duplicate_faces = r.duplicate_faces();
    report.flipped_faces = r.flipped_faces();
    report.consistently_oriented = r.consistently_oriented();
  }
  info.triangle_count = response.triangle_count();
  info.bounds_min = FromProto(response.bounds_min());
  info.bounds_max = FromProto(response.bounds_max());
  info.interactable_objects = response.interactable_objects();
  info.build_seconds = response.build_seconds();
  return info;
}

SessionInfo FromProto(const v1::CreateSessionResponse& response) {
  return {response.session_id(), FromProto(response.start_position())};
}

Path FromProto(const v1::PlanPathResponse& response) {
  Path path;
  path.waypoints.reserve(response.waypoints_size());
  for (const v1::Vec3& w : response.waypoints()) path.waypoints.push_back(FromProto(w));
  path.length = response.length();
  path.partial = response.partial();
  path.goal_distance = response.goal_distance();
  return path;
}

std::vector<Goal> FromProto(const v1::SampleGoalsResponse& response) {
  std::vector<Goal> goals;
  goals.reserve(response.goals_size());
  for (const v1::Goal& goal : response.goals()) goals.push_back(FromProto(goal));
  return goals;
}

Skeleton FromProto(const v1::Skeleton& skeleton) {
  Skeleton out;
  out.joint_names.assign(skeleton.joint_names().begin(), skeleton.joint_names().end());
  out.parents.assign(skeleton.parents().begin(), skeleton.parents().end());
  out.rest_offsets.reserve(skeleton.rest_offsets_size());
  for (const v1::Vec3& v : skeleton.rest_offsets()) out.rest_offsets.push_back(FromProto(v));
  return out;
}

TaskPlan FromProto(const v1::TaskPlan& plan) {
  TaskPlan out;
  out.waypoints.reserve(plan.waypoints_size());
  for (const v1::Vec3& w : plan.waypoints()) out.waypoints.push_back(FromProto(w));
  out.partial = plan.partial();
  if (plan.has_goal()) out.goal = FromProto(plan.goal());
  out.action = FromProto(plan.action());
  return out;
}

Frame FromProto(const v1::Frame& frame) {
  Frame out;
  out.time = frame.time();
  out.root_translation = FromProto(frame.root().translation());
  // The wire's unset rotation means the identity, not (0, 0, 0, 0).
  if (frame.root().has_rotation()) out.root_rotation = FromProto(frame.root().rotation());
  out.local_rotations.reserve(frame.local_rotations_size());
  for (const v1::Quaternion& q : frame.local_rotations())
    out.local_rotations.push_back(FromProto(q));
  out.global_positions.reserve(frame.global_positions_size());
  for (const v1::Vec3& p : frame.global_positions()) out.global_positions.push_back(FromProto(p));
  out.contacts.assign(frame.contacts().begin(), frame.contacts().end());
  out.action_weights.assign(frame.action_weights().begin(), frame.action_weights().end());
  out.phase = FromProto(frame.phase());
  return out;
}

StreamEnd FromProto(const v1::StreamEnd& end) { return {FromProto(end.reason()), end.detail()}; }

Error FromStatus(const grpc::Status& status) {
  const int code = static_cast<int>(status.error_code());
  Error error;
  error.code = (code >= static_cast<int>(ErrorCode::kOk) &&
                code <= static_cast<int>(ErrorCode::kUnauthenticated))
                   ? static_cast<ErrorCode>(code)
                   : ErrorCode::kUnknown;
  error.message = status.error_message();
  return error;
}

}  // namespace samp::client::internal
