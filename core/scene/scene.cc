#include "core/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_format.h"
#include "core/scene/object_frame.h"
#include "core/scene/scene_index.h"

namespace samp::scene {
namespace {

constexpr size_t kMaxIdLength = 128;

bool IsIdChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '-';
}

absl::Status ValidateId(const std::string& id) {
  if (id.empty()) return absl::InvalidArgumentError("id is empty");
  if (id.size() > kMaxIdLength) {
    return absl::InvalidArgumentError(
        absl::StrFormat("id has %d characters, at most %d allowed", id.size(), kMaxIdLength));
  }
  for (char c : id) {
    if (!IsIdChar(c)) {
      return absl::InvalidArgumentError("id may only contain letters, digits, '_', '.' and '-'");
    }
  }
  return absl::OkStatus();
}

absl::Status ValidatePose(const geometry::Rigid& pose) {
  if (!pose.matrix().allFinite()) return absl::InvalidArgumentError("pose is not finite");
  const Eigen::Matrix3f r = pose.linear();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3f::Identity(), 1e-3f) || r.determinant() < 0.0f) {
    return absl::InvalidArgumentError("pose is not a rotation plus translation");
  }
  const Eigen::RowVector4f last = pose.matrix().row(3);
  if (!last.isApprox(Eigen::RowVector4f(0, 0, 0, 1))) {
    return absl::InvalidArgumentError("pose has a projective last row");
  }
  return absl::OkStatus();
}

// For messages: ids are only quoted once they are known to be printable.
std::string ObjectName(size_t index, const std::string& id) {
  if (ValidateId(id).ok()) return absl::StrFormat("objects[%d] '%s'", index, id);
  return absl::StrFormat("objects[%d]", index);
}

absl::Status WithObject(const absl::Status& status, size_t index, const std::string& id) {
  return absl::Status(status.code(),
                      absl::StrFormat("%s: %s", ObjectName(index, id), status.message()));
}

absl::Status ValidateOptions(const SceneBuildOptions& options) {
  if (!(options.occupancy_cell_size >= 0.01f && options.occupancy_cell_size <= 1.0f)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "occupancy_cell_size must be in [0.01, 1] m, got %g", options.occupancy_cell_size));
  }
  if (options.max_occupancy_cells == 0 || options.max_total_triangles == 0 ||
      options.max_distance_evaluations == 0) {
    return absl::InvalidArgumentError(
        "max_occupancy_cells, max_total_triangles and max_distance_evaluations must be > 0");
  }
  return absl::OkStatus();
}

// The 512 cell occupancies of an interaction grid over `box`.
std::array<float, InteractionGrid::kCells> GridOccupancy(const geometry::Rigid& box_to_world,
                                                         const Vec3& half_extents,
                                                         const SurfaceIndex& surface,
                                                         const OccupancyField& field) {
  // An empty placeholder grid gives the cell centres; the occupancy is then
  // measured at exactly those points.
  const InteractionGrid layout(box_to_world, half_extents, {});
  const float cell = layout.cell_size().maxCoeff();
  std::array<float, InteractionGrid::kCells> occupancy;
  for (int c = 0; c < InteractionGrid::kCells; ++c) {
    const Vec3& p = layout.world_centres()[c];
    occupancy[c] = cell > 0.0f ? OccupancyValue(surface.Distance(p), field.Inside(p), cell) : 0.0f;
  }
  return occupancy;
}

size_t MeshBytes(const TriangleMesh& mesh) {
  return mesh.vertices.capacity() * sizeof(Vec3) +
         mesh.triangles.capacity() * sizeof(mesh.triangles[0]);
}

}  // namespace

Scene::Scene() = default;
Scene::~Scene() = default;

absl::StatusOr<std::unique_ptr<const Scene>> Scene::Build(std::vector<ObjectInput> objects,
                                                          const SceneBuildOptions& options) {
  if (absl::Status s = ValidateOptions(options); !s.ok()) return s;
  size_t total_triangles = 0;
  absl::flat_hash_set<std::string_view> ids;
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectInput& in = objects[i];
    auto fail = [&](const absl::Status& s) { return WithObject(s, i, in.id); };
    if (absl::Status s = ValidateId(in.id); !s.ok()) return fail(s);
    if (!ids.insert(in.id).second) {
      return fail(absl::InvalidArgumentError("id is used by an earlier object"));
    }
    if (CategoryName(in.category).empty()) {
      return fail(absl::InvalidArgumentError("category is not a known ObjectCategory"));
    }
    if (absl::Status s = ValidatePose(in.pose); !s.ok()) return fail(s);
    total_triangles += in.local_mesh.triangles.size();
    if (total_triangles > options.max_total_triangles) {
      return absl::ResourceExhaustedError(
          absl::StrFormat("the scene has more than %d triangles (at %s)",
                          options.max_total_triangles, ObjectName(i, in.id)));
    }
  }

  std::unique_ptr<Scene> scene(new Scene());
  scene->objects_.reserve(objects.size());
  for (size_t i = 0; i < objects.size(); ++i) {
    ObjectInput& in = objects[i];
    absl::StatusOr<RepairedMesh> repaired = RepairMesh(std::move(in.local_mesh), options.repair);
    if (!repaired.ok()) return WithObject(repaired.status(), i, in.id);
    SceneObject object;
    object.id = std::move(in.id);
    object.category = in.category;
    object.pose = in.pose;
    object.local_bounds = repaired->mesh.Bounds();
    Eigen::Affine3f pose = Eigen::Affine3f::Identity();
    pose.matrix() = in.pose.matrix();
    object.world_mesh = Transformed(repaired->mesh, pose);
    object.world_bounds = object.world_mesh.Bounds();
    object.repair = repaired->report;
    scene->bounds_.Extend(object.world_bounds);
    scene->objects_.push_back(std::move(object));
  }

  std::vector<const TriangleMesh*> solid;
  for (const SceneObject& object : scene->objects_) {
    if (object.category != ObjectCategory::kFloor) solid.push_back(&object.world_mesh);
  }
  VoxelizeOptions voxelize;
  voxelize.cell_size = options.occupancy_cell_size;
  voxelize.max_cells = options.max_occupancy_cells;
  voxelize.max_distance_evaluations = options.max_distance_evaluations;
  absl::StatusOr<OccupancyField> field = VoxelizeMeshes(solid, voxelize);
  if (!field.ok()) return field.status();
  scene->occupancy_ = std::make_unique<OccupancyField>(*std::move(field));
  scene->surface_index_ = std::make_unique<SurfaceIndex>(solid);

  // Grids are placed by the frame found from the world geometry, not by the
  // pose: a rotation sent in the vertices or in the transform, or a Z-up or
  // mirrored file, must give GoalNet and MotionNet the same grid.
  std::vector<NearbyMesh> solids;
  for (const SceneObject& object : scene->objects_) {
    if (object.category != ObjectCategory::kFloor) {
      solids.push_back({&object.world_mesh, object.world_bounds});
    }
  }
  for (SceneObject& object : scene->objects_) {
    if (!IsInteractable(object.category)) continue;
    std::vector<NearbyMesh> nearby;
    for (const NearbyMesh& other : solids) {
      if (other.mesh != &object.world_mesh) nearby.push_back(other);
    }
    ObjectFrameInput frame_input;
    frame_input.world_mesh = &object.world_mesh;
    frame_input.category = object.category;
    frame_input.pose = object.pose;
    frame_input.nearby = nearby;
    const ObjectFrame frame = FindObjectFrame(frame_input);
    object.grid.emplace(frame.box_to_world, frame.half_extents,
                        GridOccupancy(frame.box_to_world, frame.half_extents,
                                      *scene->surface_index_, *scene->occupancy_));
  }
  return std::unique_ptr<const Scene>(std::move(scene));
}

const SceneObject* Scene::FindObject(std::string_view id) const {
  for (const SceneObject& object : objects_) {
    if (object.id == id) return &object;
  }
  return nullptr;
}

size_t Scene::triangle_count() const {
  size_t n = 0;
  for (const SceneObject& object : objects_) n += object.world_mesh.triangles.size();
  return n;
}

float Scene::SurfaceDistance(const Vec3& p) const { return surface_index_->Distance(p); }

float Scene::PenetrationDepth(const Vec3& p) const {
  if (!occupancy_->Inside(p)) return 0.0f;
  return surface_index_->Distance(p);
}

size_t Scene::MemoryBytes() const {
  size_t bytes = sizeof(*this) + objects_.capacity() * sizeof(SceneObject);
  for (const SceneObject& object : objects_) {
    bytes += object.id.capacity() + MeshBytes(object.world_mesh);
  }
  bytes += occupancy_->MemoryBytes() + surface_index_->MemoryBytes();
  return bytes;
}

}  // namespace samp::scene
