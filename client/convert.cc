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

Path FromProto(const v1::PlanPathResponse& response) {
  Path path;
  path.waypoints.reserve(response.waypoints_size());
  for (const v1::Vec3& w : response.waypoints()) path.waypoints.push_back(FromProto(w));
  path.length = response.length();
  path.partial = response.partial();
  path.goal_distance = response.goal_distance();
  return path;
}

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
