#include "tools/motion_eval/starts.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/base/seeded_random.h"
#include "tools/motion_eval/metrics.h"

namespace samp::motion_eval {
namespace {

// FNV-1a: a hash of the target's id that is the same on every platform
// (std::hash is not), so a seed names the same starts everywhere.
uint64_t IdHash(const std::string& id) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : id) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

}  // namespace

absl::StatusOr<std::vector<Start>> DrawStarts(const scene::Scene& scene,
                                              const nav::NavMesh& navmesh,
                                              const motion::FloorMap& floor,
                                              const geometry::Aabb& area,
                                              const scene::SceneObject* target, uint64_t seed,
                                              int count, const StartOptions& options) {
  if (count < 0) return absl::InvalidArgumentError(absl::StrCat("count: negative, got ", count));
  if (area.Empty()) return absl::InvalidArgumentError("area: empty");
  base::SeededRandom random(seed * 0x9e3779b97f4a7c15ull ^
                            IdHash(target != nullptr ? target->id : ""));
  std::vector<Start> starts;
  for (int draw = 0; draw < options.max_draws && static_cast<int>(starts.size()) < count; ++draw) {
    // Both coordinates and the heading are drawn on every try, so the
    // stream's position depends only on the number of tries.
    const float x = random.Uniform(area.min.x(), area.max.x());
    const float z = random.Uniform(area.min.z(), area.max.z());
    const float heading = random.Uniform(-180.0f, 180.0f);
    absl::StatusOr<Vec3> on_mesh =
        navmesh.NearestNavigable(Vec3(x, floor.HeightAt(x, z), z), options.on_mesh_tolerance);
    if (!on_mesh.ok()) continue;  // off the navigable floor (NotFound)
    // Recast finds floor with headroom inside a closed piece taller than
    // the agent (a wardrobe's shell): an island no path reaches.
    bool in_furniture = false;
    for (const scene::SceneObject& object : scene.objects()) {
      in_furniture = in_furniture || (object.category != scene::ObjectCategory::kFloor &&
                                      FootprintDistance(object, *on_mesh) == 0.0f);
    }
    if (in_furniture) continue;
    if (target != nullptr && FootprintDistance(*target, *on_mesh) < options.min_target_distance) {
      continue;
    }
    starts.push_back({on_mesh->x(), on_mesh->z(), heading});
  }
  if (static_cast<int>(starts.size()) < count) {
    return absl::ResourceExhaustedError(
        absl::StrCat("starts: ", options.max_draws, " draws gave ", starts.size(), " of ", count,
                     " points on the navigable floor at least ", options.min_target_distance,
                     " m from '", target != nullptr ? target->id : "", "'"));
  }
  return starts;
}

geometry::Aabb FloorArea(const scene::Scene& scene) {
  geometry::Aabb area;
  for (const scene::SceneObject& object : scene.objects()) {
    if (object.category == scene::ObjectCategory::kFloor) area.Extend(object.world_bounds);
  }
  if (area.Empty()) area = scene.bounds();
  area.min.y() = scene.bounds().min.y();
  area.max.y() = scene.bounds().max.y();
  return area;
}

}  // namespace samp::motion_eval
