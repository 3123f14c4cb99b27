#include "server/convert.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/model/latent.h"

namespace samp::server {
namespace {

using geometry::Vec3;

constexpr size_t kMaxIdLength = 128;
constexpr float kDefaultCellSize = 0.05f;
// scene::SceneBuildOptions::occupancy_cell_size's limits.
constexpr float kMinCellSize = 0.01f;
constexpr float kMaxCellSize = 1.0f;
// Below this a quaternion's direction is noise; normalising it would invent a
// rotation the client did not mean.
constexpr float kMinQuaternionNorm = 1e-6f;

// Keeps the code, puts the field path in front of the message.
absl::Status WithPath(absl::string_view path, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat(path, ": ", status.message()));
}

absl::Status Invalid(absl::string_view path, absl::string_view what) {
  return absl::InvalidArgumentError(absl::StrCat(path, ": ", what));
}

absl::Status OverLimit(absl::string_view path, size_t value, absl::string_view unit, size_t limit) {
  return absl::ResourceExhaustedError(
      absl::StrCat(path, ": ", value, " ", unit, ", more than the server's limit of ", limit));
}

absl::Status CheckFinite(float value, absl::string_view path) {
  if (!std::isfinite(value)) return Invalid(path, absl::StrCat("must be finite, got ", value));
  return absl::OkStatus();
}

absl::Status CheckObjectId(absl::string_view id, absl::string_view path) {
  bool ok = !id.empty() && id.size() <= kMaxIdLength;
  for (char c : id) {
    ok = ok &&
         (absl::ascii_isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-');
  }
  if (!ok) {
    return Invalid(
        path, absl::StrCat("must be 1 to ", kMaxIdLength, " characters of [A-Za-z0-9_.-], got ",
                           QuoteForError(std::string_view(id.data(), id.size()))));
  }
  return absl::OkStatus();
}

absl::StatusOr<float> ToUnitScale(float unit_scale, absl::string_view path) {
  if (unit_scale == 0.0f) return 1.0f;  // unset
  if (!std::isfinite(unit_scale) || unit_scale < 0.0f) {
    return Invalid(path, absl::StrCat("must be > 0 (or unset for 1), got ", unit_scale));
  }
  return unit_scale;
}

absl::StatusOr<geometry::UpAxis> ToUpAxis(samp::v1::UpAxis up_axis, absl::string_view path) {
  switch (up_axis) {
    case samp::v1::UP_AXIS_UNSPECIFIED:
    case samp::v1::UP_AXIS_Y:
      return geometry::UpAxis::kY;
    case samp::v1::UP_AXIS_Z:
      return geometry::UpAxis::kZ;
    default:
      return Invalid(path, absl::StrCat("unknown value ", static_cast<int>(up_axis)));
  }
}

absl::StatusOr<scene::MeshFormat> ToMeshFormat(samp::v1::MeshFormat format,
                                               absl::string_view path) {
  switch (format) {
    case samp::v1::MESH_FORMAT_OBJ:
      return scene::MeshFormat::kObj;
    case samp::v1::MESH_FORMAT_PLY:
      return scene::MeshFormat::kPly;
    case samp::v1::MESH_FORMAT_OFF:
      return scene::MeshFormat::kOff;
    case samp::v1::MESH_FORMAT_GLB:
      return scene::MeshFormat::kGlb;
    case samp::v1::MESH_FORMAT_UNSPECIFIED:
      return Invalid(path, "must be set (OBJ, PLY, OFF or GLB)");
    default:
      return Invalid(path, absl::StrCat("unknown value ", static_cast<int>(format)));
  }
}

// Shape checks of a mesh that need no parsing. Returns the number of inline
// triangles (0 for a file, whose count is known only after import).
absl::StatusOr<size_t> CheckMeshShape(const samp::v1::Mesh& mesh, absl::string_view path,
                                      const RequestLimits& limits) {
  SAMP_RETURN_IF_ERROR(ToUnitScale(mesh.unit_scale(), absl::StrCat(path, ".unit_scale")).status());
  SAMP_RETURN_IF_ERROR(ToUpAxis(mesh.up_axis(), absl::StrCat(path, ".up_axis")).status());
  switch (mesh.source_case()) {
    case samp::v1::Mesh::kTriangles: {
      const samp::v1::TriangleArrays& t = mesh.triangles();
      if (t.positions_size() % 3 != 0) {
        return Invalid(absl::StrCat(path, ".triangles.positions"),
                       absl::StrCat("length ", t.positions_size(), " is not a multiple of 3"));
      }
      if (t.indices_size() % 3 != 0) {
        return Invalid(absl::StrCat(path, ".triangles.indices"),
                       absl::StrCat("length ", t.indices_size(), " is not a multiple of 3"));
      }
      const size_t triangles = static_cast<size_t>(t.indices_size()) / 3;
      if (triangles > limits.max_object_triangles) {
        return OverLimit(absl::StrCat(path, ".triangles.indices"), triangles, "triangles",
                         limits.max_object_triangles);
      }
      return triangles;
    }
    case samp::v1::Mesh::kFile: {
      const samp::v1::MeshFile& f = mesh.file();
      SAMP_RETURN_IF_ERROR(ToMeshFormat(f.format(), absl::StrCat(path, ".file.format")).status());
      if (f.data().size() > limits.max_file_bytes) {
        return OverLimit(absl::StrCat(path, ".file.data"), f.data().size(), "bytes",
                         limits.max_file_bytes);
      }
      return size_t{0};
    }
    case samp::v1::Mesh::SOURCE_NOT_SET:
      break;
  }
  return Invalid(path, "must give either triangles or a file");
}

// The cheap part of converting one object: everything but the mesh import.
struct ObjectHeader {
  scene::ObjectCategory category;
  Placement placement;
};

absl::StatusOr<ObjectHeader> CheckObject(const samp::v1::SceneObject& object,
                                         absl::string_view path) {
  SAMP_RETURN_IF_ERROR(CheckObjectId(object.id(), absl::StrCat(path, ".id")));
  ObjectHeader header;
  SAMP_ASSIGN_OR_RETURN(header.category,
                        ToCategory(object.category(), absl::StrCat(path, ".category")));
  SAMP_ASSIGN_OR_RETURN(header.placement,
                        ToPlacement(object.transform(), absl::StrCat(path, ".transform")));
  return header;
}

absl::StatusOr<float> ToCellSize(float cell_size) {
  if (cell_size == 0.0f) return kDefaultCellSize;
  if (!(cell_size >= kMinCellSize && cell_size <= kMaxCellSize)) {
    return Invalid("occupancy_cell_size",
                   absl::StrCat("must be in [", kMinCellSize, ", ", kMaxCellSize,
                                "] m (or unset for ", kDefaultCellSize, "), got ", cell_size));
  }
  return cell_size;
}

absl::StatusOr<scene::TriangleMesh> ImportMesh(const samp::v1::Mesh& mesh, absl::string_view path,
                                               const scene::ImportLimits& limits) {
  if (mesh.source_case() == samp::v1::Mesh::kTriangles) {
    const samp::v1::TriangleArrays& t = mesh.triangles();
    absl::StatusOr<scene::TriangleMesh> imported = scene::ImportTriangleArrays(
        absl::MakeConstSpan(t.positions().data(), t.positions_size()),
        absl::MakeConstSpan(t.indices().data(), t.indices_size()), limits);
    if (!imported.ok()) return WithPath(absl::StrCat(path, ".triangles"), imported.status());
    return imported;
  }
  SAMP_ASSIGN_OR_RETURN(scene::MeshFormat format,
                        ToMeshFormat(mesh.file().format(), absl::StrCat(path, ".file.format")));
  absl::StatusOr<scene::TriangleMesh> imported =
      scene::ImportMeshFile(format, mesh.file().data(), limits);
  if (!imported.ok()) return WithPath(absl::StrCat(path, ".file.data"), imported.status());
  return imported;
}

}  // namespace

absl::StatusOr<Vec3> ToPoint(const samp::v1::Vec3& v, absl::string_view path) {
  SAMP_RETURN_IF_ERROR(CheckFinite(v.x(), absl::StrCat(path, ".x")));
  SAMP_RETURN_IF_ERROR(CheckFinite(v.y(), absl::StrCat(path, ".y")));
  SAMP_RETURN_IF_ERROR(CheckFinite(v.z(), absl::StrCat(path, ".z")));
  return Vec3(v.x(), v.y(), v.z());
}

absl::StatusOr<scene::ObjectCategory> ToCategory(samp::v1::ObjectCategory category,
                                                 absl::string_view path) {
  using scene::ObjectCategory;
  switch (category) {
    case samp::v1::OBJECT_CATEGORY_FLOOR:
      return ObjectCategory::kFloor;
    case samp::v1::OBJECT_CATEGORY_WALL:
      return ObjectCategory::kWall;
    case samp::v1::OBJECT_CATEGORY_OBSTACLE:
      return ObjectCategory::kObstacle;
    case samp::v1::OBJECT_CATEGORY_CHAIR:
      return ObjectCategory::kChair;
    case samp::v1::OBJECT_CATEGORY_ARMCHAIR:
      return ObjectCategory::kArmchair;
    case samp::v1::OBJECT_CATEGORY_STOOL:
      return ObjectCategory::kStool;
    case samp::v1::OBJECT_CATEGORY_BENCH:
      return ObjectCategory::kBench;
    case samp::v1::OBJECT_CATEGORY_SOFA:
      return ObjectCategory::kSofa;
    case samp::v1::OBJECT_CATEGORY_L_SHAPED_SOFA:
      return ObjectCategory::kLShapedSofa;
    case samp::v1::OBJECT_CATEGORY_BED:
      return ObjectCategory::kBed;
    case samp::v1::OBJECT_CATEGORY_TABLE:
      return ObjectCategory::kTable;
    case samp::v1::OBJECT_CATEGORY_UNSPECIFIED:
      return Invalid(path, "must be set (OBJECT_CATEGORY_UNSPECIFIED is not a category)");
    default:
      return Invalid(path, absl::StrCat("unknown value ", static_cast<int>(category)));
  }
}

absl::StatusOr<Placement> ToPlacement(const samp::v1::Transform& transform,
                                      absl::string_view path) {
  Placement placement;
  SAMP_ASSIGN_OR_RETURN(Vec3 translation,
                        ToPoint(transform.translation(), absl::StrCat(path, ".translation")));

  const samp::v1::Quaternion& q = transform.rotation();
  const std::string rotation_path = absl::StrCat(path, ".rotation");
  SAMP_RETURN_IF_ERROR(CheckFinite(q.x(), absl::StrCat(rotation_path, ".x")));
  SAMP_RETURN_IF_ERROR(CheckFinite(q.y(), absl::StrCat(rotation_path, ".y")));
  SAMP_RETURN_IF_ERROR(CheckFinite(q.z(), absl::StrCat(rotation_path, ".z")));
  SAMP_RETURN_IF_ERROR(CheckFinite(q.w(), absl::StrCat(rotation_path, ".w")));
  geometry::Quat rotation = geometry::Quat::Identity();
  const bool unset = q.x() == 0 && q.y() == 0 && q.z() == 0 && q.w() == 0;
  if (!unset) {
    const geometry::Quat given(q.w(), q.x(), q.y(), q.z());  // Eigen's order is w, x, y, z
    const float norm = given.norm();
    if (!(norm >= kMinQuaternionNorm) || !std::isfinite(norm)) {
      return Invalid(rotation_path, absl::StrCat("norm ", norm,
                                                 " cannot be normalised; send a unit quaternion "
                                                 "(or all zero for the identity)"));
    }
    rotation = given.normalized();
  }
  placement.pose = geometry::Rigid::Identity();
  placement.pose.translate(translation);
  placement.pose.rotate(rotation);

  const samp::v1::Vec3& s = transform.scale();
  if (!(s.x() == 0 && s.y() == 0 && s.z() == 0)) {
    const std::string scale_path = absl::StrCat(path, ".scale");
    const std::pair<const char*, float> components[] = {{"x", s.x()}, {"y", s.y()}, {"z", s.z()}};
    for (const auto& [axis, value] : components) {
      if (!std::isfinite(value) || !(value > 0.0f)) {
        return Invalid(absl::StrCat(scale_path, ".", axis),
                       absl::StrCat("must be finite and > 0, got ", value));
      }
    }
    placement.scale = Vec3(s.x(), s.y(), s.z());
  }
  return placement;
}

scene::ImportLimits ToImportLimits(const RequestLimits& limits) {
  scene::ImportLimits import;
  import.max_file_bytes = limits.max_file_bytes;
  import.max_triangles = limits.max_object_triangles;
  // A triangle soup has three vertices per triangle; more vertices than that
  // cannot all be used.
  import.max_vertices = limits.max_object_triangles > std::numeric_limits<size_t>::max() / 3
                            ? std::numeric_limits<size_t>::max()
                            : 3 * limits.max_object_triangles;
  return import;
}

absl::Status ValidateSetSceneRequest(const samp::v1::SetSceneRequest& request,
                                     const RequestLimits& limits) {
  const size_t count = static_cast<size_t>(request.objects_size());
  if (count == 0) return Invalid("objects", "a scene needs at least one object");
  if (count > limits.max_objects) {
    return OverLimit("objects", count, "objects", limits.max_objects);
  }
  SAMP_RETURN_IF_ERROR(ToCellSize(request.occupancy_cell_size()).status());

  absl::flat_hash_map<absl::string_view, size_t> first_index;
  size_t inline_triangles = 0;
  for (size_t i = 0; i < count; ++i) {
    const samp::v1::SceneObject& object = request.objects(static_cast<int>(i));
    const std::string path = absl::StrCat("objects[", i, "]");
    SAMP_RETURN_IF_ERROR(CheckObject(object, path).status());
    auto [it, inserted] = first_index.emplace(object.id(), i);
    if (!inserted) {
      return Invalid(absl::StrCat(path, ".id"),
                     absl::StrCat(QuoteForError(object.id()), " is already the id of objects[",
                                  it->second, "]"));
    }
    SAMP_ASSIGN_OR_RETURN(size_t triangles,
                          CheckMeshShape(object.mesh(), absl::StrCat(path, ".mesh"), limits));
    inline_triangles += triangles;
  }
  if (inline_triangles > limits.max_scene_triangles) {
    return OverLimit("objects", inline_triangles, "triangles in total", limits.max_scene_triangles);
  }
  return absl::OkStatus();
}

absl::StatusOr<SceneBuildInput> ToSceneBuildInput(const samp::v1::SetSceneRequest& request,
                                                  const RequestLimits& limits) {
  SAMP_RETURN_IF_ERROR(ValidateSetSceneRequest(request, limits));
  SceneBuildInput input;
  SAMP_ASSIGN_OR_RETURN(input.options.occupancy_cell_size,
                        ToCellSize(request.occupancy_cell_size()));
  input.options.max_occupancy_cells = limits.max_occupancy_cells;
  input.options.max_total_triangles = limits.max_scene_triangles;

  const scene::ImportLimits import_limits = ToImportLimits(limits);
  input.objects.reserve(request.objects_size());
  for (int i = 0; i < request.objects_size(); ++i) {
    const samp::v1::SceneObject& object = request.objects(i);
    const std::string path = absl::StrCat("objects[", i, "]");
    SAMP_ASSIGN_OR_RETURN(ObjectHeader header, CheckObject(object, path));
    const std::string mesh_path = absl::StrCat(path, ".mesh");
    SAMP_ASSIGN_OR_RETURN(scene::TriangleMesh mesh,
                          ImportMesh(object.mesh(), mesh_path, import_limits));

    scene::MeshPlacement placement;
    SAMP_ASSIGN_OR_RETURN(placement.unit_scale,
                          ToUnitScale(object.mesh().unit_scale(), mesh_path + ".unit_scale"));
    SAMP_ASSIGN_OR_RETURN(placement.up_axis,
                          ToUpAxis(object.mesh().up_axis(), mesh_path + ".up_axis"));
    placement.scale = header.placement.scale;
    placement.pose = header.placement.pose;

    scene::ObjectInput converted;
    converted.id = object.id();
    converted.category = header.category;
    converted.local_mesh = scene::Transformed(mesh, scene::LocalFromFile(placement));
    converted.pose = header.placement.pose;
    input.objects.push_back(std::move(converted));
  }
  SAMP_RETURN_IF_ERROR(CheckNavWork(input.objects, limits));
  return input;
}

absl::Status CheckNavWork(const std::vector<scene::ObjectInput>& objects,
                          const RequestLimits& limits) {
  // Every vertex placed, as Scene::Build will place it; repair only drops
  // vertices, so the scene's bounds can only be smaller.
  geometry::Aabb bounds;
  for (const scene::ObjectInput& object : objects) {
    for (const geometry::Vec3& v : object.local_mesh.vertices) bounds.Extend(object.pose * v);
  }
  const nav::HeightfieldSize size =
      nav::HeightfieldSizeFor(bounds, nav::AgentParams(), nav::NavBuildOptions());
  const std::pair<const char*, size_t> bounds_by[] = {
      {"max_nav_heightfield_cells", limits.max_nav_heightfield_cells},
      {"max_nav_scene_columns", limits.max_nav_scene_columns},
  };
  for (const auto& [flag, limit] : bounds_by) {
    if (size.columns() <= static_cast<double>(limit)) continue;
    const geometry::Vec3 extent = bounds.Size();
    return absl::ResourceExhaustedError(absl::StrFormat(
        "objects: the scene spans %.0f x %.0f m, so the navmesh of the default agent needs "
        "%.0f x %.0f columns of %.3g m (%.1f M), more than the server's limit of %.1f M "
        "(--%s); reduce the scene's horizontal extent (every object counts, the floor too)",
        extent.x(), extent.z(), size.width, size.depth, size.cell_size, size.columns() / 1e6,
        static_cast<double>(limit) / 1e6, flag));
  }
  return absl::OkStatus();
}

absl::StatusOr<nav::AgentParams> ToAgent(const samp::v1::Agent& agent) {
  nav::AgentParams params;
  SAMP_RETURN_IF_ERROR(CheckFinite(agent.radius(), "agent.radius"));
  SAMP_RETURN_IF_ERROR(CheckFinite(agent.height(), "agent.height"));
  if (agent.radius() != 0.0f) params.radius = agent.radius();
  if (agent.height() != 0.0f) params.height = agent.height();
  SAMP_RETURN_IF_ERROR(nav::ValidateAgent(params));
  return params;
}

absl::StatusOr<PathQuery> ToPathQuery(const samp::v1::PlanPathRequest& request) {
  if (request.scene_id().empty()) return Invalid("scene_id", "must be set");
  PathQuery query;
  SAMP_ASSIGN_OR_RETURN(query.start, ToPoint(request.start(), "start"));
  SAMP_ASSIGN_OR_RETURN(query.goal, ToPoint(request.goal(), "goal"));
  SAMP_ASSIGN_OR_RETURN(query.agent, ToAgent(request.agent()));
  return query;
}

absl::StatusOr<SessionStart> ToSessionStart(const samp::v1::CreateSessionRequest& request) {
  if (request.scene_id().empty()) return Invalid("scene_id", "must be set");
  SessionStart start;
  SAMP_ASSIGN_OR_RETURN(start.options.start_position,
                        ToPoint(request.start_position(), "start_position"));
  SAMP_RETURN_IF_ERROR(CheckFinite(request.start_heading(), "start_heading"));
  start.options.start_heading = request.start_heading();
  start.options.seed = request.seed();
  if (request.has_latent_sigma()) {
    const float sigma = request.latent_sigma();
    if (!std::isfinite(sigma) || sigma < 0.0f || sigma > model::kMaxLatentSigma) {
      return Invalid("latent_sigma",
                     absl::StrCat("must be in [0, ", model::kMaxLatentSigma, "], got ", sigma));
    }
    start.options.latent_sigma = sigma;
  }
  SAMP_ASSIGN_OR_RETURN(start.agent, ToAgent(request.agent()));
  return start;
}

absl::StatusOr<clip::Action> ToInteractionAction(samp::v1::Action action, absl::string_view path) {
  switch (action) {
    case samp::v1::ACTION_SIT:
      return clip::Action::kSit;
    case samp::v1::ACTION_LIE_DOWN:
      return clip::Action::kLieDown;
    default:
      return Invalid(path, absl::StrCat("must be ACTION_SIT or ACTION_LIE_DOWN, got ",
                                        samp::v1::Action_IsValid(action)
                                            ? samp::v1::Action_Name(action)
                                            : absl::StrCat(static_cast<int>(action))));
  }
}

absl::StatusOr<motion::Command> ToMotionCommand(const samp::v1::Command& command) {
  motion::Command out;
  const float budget = command.time_budget();
  if (!std::isfinite(budget) || budget < 0.0f || budget > motion::kMaxTaskBudgetSeconds) {
    return Invalid("command.time_budget",
                   absl::StrCat("must be in [0, ", motion::kMaxTaskBudgetSeconds,
                                "] seconds (0 for the default ", motion::kDefaultTaskBudgetSeconds,
                                "), got ", budget));
  }
  out.time_budget_s = budget == 0.0f ? motion::kDefaultTaskBudgetSeconds : budget;
  switch (command.kind_case()) {
    case samp::v1::Command::kLocomote: {
      motion::LocomoteCommand locomote;
      SAMP_ASSIGN_OR_RETURN(locomote.direction,
                            ToPoint(command.locomote().direction(), "command.locomote.direction"));
      SAMP_RETURN_IF_ERROR(CheckFinite(command.locomote().speed(), "command.locomote.speed"));
      locomote.speed = command.locomote().speed();
      locomote.run = command.locomote().run();
      out.kind = locomote;
      break;
    }
    case samp::v1::Command::kGoTo: {
      motion::GoToCommand go_to;
      SAMP_ASSIGN_OR_RETURN(go_to.target,
                            ToPoint(command.go_to().target(), "command.go_to.target"));
      go_to.run = command.go_to().run();
      out.kind = go_to;
      break;
    }
    case samp::v1::Command::kInteract: {
      const samp::v1::Command::Interact& interact = command.interact();
      motion::InteractCommand converted;
      if (interact.object_id().empty()) return Invalid("command.interact.object_id", "must be set");
      converted.object_id = interact.object_id();
      SAMP_ASSIGN_OR_RETURN(converted.action,
                            ToInteractionAction(interact.action(), "command.interact.action"));
      if (interact.has_goal()) {
        motion::InteractionGoal goal;
        SAMP_ASSIGN_OR_RETURN(
            goal.position, ToPoint(interact.goal().position(), "command.interact.goal.position"));
        SAMP_ASSIGN_OR_RETURN(goal.forward,
                              ToPoint(interact.goal().forward(), "command.interact.goal.forward"));
        converted.goal = goal;
      }
      const samp::v1::Command::ReachTolerance& tolerance = interact.tolerance();
      if (tolerance.position() != 0.0f) converted.tolerances.position = tolerance.position();
      if (tolerance.facing_degrees() != 0.0f) {
        converted.tolerances.facing_degrees = tolerance.facing_degrees();
      }
      if (tolerance.penetration() != 0.0f) {
        converted.tolerances.penetration = tolerance.penetration();
      }
      SAMP_RETURN_IF_ERROR(
          motion::ValidateReachTolerances(converted.tolerances, "command.interact.tolerance"));
      out.kind = std::move(converted);
      break;
    }
    case samp::v1::Command::kStandUp:
      out.kind = motion::StandUpCommand{};
      break;
    case samp::v1::Command::kIdle:
      out.kind = motion::IdleCommand{};
      break;
    case samp::v1::Command::KIND_NOT_SET:
      return Invalid("command",
                     "set one of locomote, go_to, interact, stand_up or idle "
                     "(or leave the whole command unset to go on with the current one)");
  }
  return out;
}

absl::Status WithCommandPath(const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat("command.", status.message()));
}

nav::PathLimits ToPathLimits(const RequestLimits& limits) {
  nav::PathLimits path;
  path.max_search_nodes = limits.max_path_search_nodes;
  path.max_waypoints = limits.max_path_waypoints;
  return path;
}

void ToProto(const Vec3& v, samp::v1::Vec3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

void ToProto(const scene::Scene& scene, samp::v1::SetSceneResponse* out) {
  uint32_t interactable = 0;
  for (const scene::SceneObject& object : scene.objects()) {
    samp::v1::RepairReport* report = out->add_repairs();
    report->set_object_id(object.id);
    report->set_input_triangles(object.repair.input_triangles);
    report->set_output_triangles(object.repair.output_triangles);
    report->set_merged_vertices(object.repair.merged_vertices);
    report->set_degenerate_faces(object.repair.degenerate_faces);
    report->set_duplicate_faces(object.repair.duplicate_faces);
    report->set_flipped_faces(object.repair.flipped_faces);
    report->set_consistently_oriented(object.repair.consistently_oriented);
    if (object.grid.has_value()) ++interactable;
  }
  out->set_triangle_count(static_cast<uint32_t>(scene.triangle_count()));
  ToProto(scene.bounds().min, out->mutable_bounds_min());
  ToProto(scene.bounds().max, out->mutable_bounds_max());
  out->set_interactable_objects(interactable);
}

void ToProto(const nav::Path& path, samp::v1::PlanPathResponse* out) {
  for (const Vec3& p : path.waypoints) ToProto(p, out->add_waypoints());
  out->set_length(path.length);
  out->set_partial(path.partial);
  out->set_goal_distance(path.goal_distance);
}

void ToProto(const geometry::Quat& q, samp::v1::Quaternion* out) {
  out->set_x(q.x());
  out->set_y(q.y());
  out->set_z(q.z());
  out->set_w(q.w());
}

samp::v1::Phase ToProto(motion::Phase phase) {
  switch (phase) {
    case motion::Phase::kIdle:
      return samp::v1::PHASE_IDLE;
    case motion::Phase::kLocomoting:
      return samp::v1::PHASE_LOCOMOTING;
    case motion::Phase::kNavigating:
      return samp::v1::PHASE_NAVIGATING;
    case motion::Phase::kApproaching:
      return samp::v1::PHASE_APPROACHING;
    case motion::Phase::kSittingDown:
      return samp::v1::PHASE_SITTING_DOWN;
    case motion::Phase::kSeated:
      return samp::v1::PHASE_SEATED;
    case motion::Phase::kLyingDown:
      return samp::v1::PHASE_LYING_DOWN;
    case motion::Phase::kLying:
      return samp::v1::PHASE_LYING;
    case motion::Phase::kStandingUp:
      return samp::v1::PHASE_STANDING_UP;
  }
  return samp::v1::PHASE_UNSPECIFIED;
}

samp::v1::Action ToProto(clip::Action action) {
  switch (action) {
    case clip::Action::kIdle:
      return samp::v1::ACTION_IDLE;
    case clip::Action::kWalk:
      return samp::v1::ACTION_WALK;
    case clip::Action::kRun:
      return samp::v1::ACTION_RUN;
    case clip::Action::kSit:
      return samp::v1::ACTION_SIT;
    case clip::Action::kLieDown:
      return samp::v1::ACTION_LIE_DOWN;
  }
  return samp::v1::ACTION_UNSPECIFIED;
}

void ToProto(const skeleton::Skeleton& skeleton, samp::v1::Skeleton* out) {
  for (skeleton::Joint joint : skeleton::AllJoints()) {
    out->add_joint_names(std::string(skeleton::JointName(joint)));
    out->add_parents(skeleton::Parent(joint));
    ToProto(skeleton.RestOffset(joint), out->add_rest_offsets());
  }
}

void ToProto(const motion::TaskPlan& plan, samp::v1::TaskPlan* out) {
  for (const Vec3& p : plan.waypoints) ToProto(p, out->add_waypoints());
  out->set_partial(plan.partial);
  if (plan.goal.has_value()) {
    ToProto(plan.goal->position, out->mutable_goal()->mutable_position());
    ToProto(plan.goal->forward, out->mutable_goal()->mutable_forward());
  }
  if (plan.action == clip::Action::kSit || plan.action == clip::Action::kLieDown) {
    out->set_action(ToProto(plan.action));
  }
}

void ToProto(const motion::CharacterFrame& frame, samp::v1::Frame* out) {
  out->Clear();
  out->set_time(frame.time);
  ToProto(Vec3(frame.root.translation()), out->mutable_root()->mutable_translation());
  ToProto(geometry::Quat(frame.root.rotation()), out->mutable_root()->mutable_rotation());
  for (const geometry::Quat& q : frame.local_rotations) ToProto(q, out->add_local_rotations());
  for (const Vec3& p : frame.global_positions) ToProto(p, out->add_global_positions());
  for (float c : frame.contacts) out->add_contacts(c);
  for (float a : frame.actions) out->add_action_weights(a);
  out->set_phase(ToProto(frame.phase));
}

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  const absl::string_view message = status.message();  // Debian's abseil: not std's
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()),
                      BoundedLine(std::string_view(message.data(), message.size())));
}

}  // namespace samp::server
