#include "client/cli/scene_spec.h"

namespace samp::cli {

client::ObjectCategory ToClientCategory(scene::ObjectCategory category) {
  switch (category) {
    case scene::ObjectCategory::kFloor:
      return client::ObjectCategory::kFloor;
    case scene::ObjectCategory::kWall:
      return client::ObjectCategory::kWall;
    case scene::ObjectCategory::kObstacle:
      return client::ObjectCategory::kObstacle;
    case scene::ObjectCategory::kChair:
      return client::ObjectCategory::kChair;
    case scene::ObjectCategory::kArmchair:
      return client::ObjectCategory::kArmchair;
    case scene::ObjectCategory::kStool:
      return client::ObjectCategory::kStool;
    case scene::ObjectCategory::kBench:
      return client::ObjectCategory::kBench;
    case scene::ObjectCategory::kSofa:
      return client::ObjectCategory::kSofa;
    case scene::ObjectCategory::kLShapedSofa:
      return client::ObjectCategory::kLShapedSofa;
    case scene::ObjectCategory::kBed:
      return client::ObjectCategory::kBed;
    case scene::ObjectCategory::kTable:
      return client::ObjectCategory::kTable;
  }
  return client::ObjectCategory::kObstacle;
}

client::ObjectSpec ToObjectSpec(const furniture::PlacedObject& object) {
  client::ObjectSpec spec;
  spec.id = object.id;
  spec.category = ToClientCategory(object.category);
  client::TriangleArrays triangles;
  triangles.positions.reserve(3 * object.local_mesh.vertices.size());
  for (const geometry::Vec3& v : object.local_mesh.vertices) {
    triangles.positions.insert(triangles.positions.end(), {v.x(), v.y(), v.z()});
  }
  triangles.indices.reserve(3 * object.local_mesh.triangles.size());
  for (const auto& t : object.local_mesh.triangles) {
    triangles.indices.insert(triangles.indices.end(), t.begin(), t.end());
  }
  spec.mesh = std::move(triangles);
  const geometry::Vec3 t = object.pose.translation();
  spec.translation = {t.x(), t.y(), t.z()};
  const geometry::Quat q(object.pose.rotation());
  spec.rotation = {q.x(), q.y(), q.z(), q.w()};
  return spec;
}

client::SceneSpec ToSceneSpec(const std::vector<furniture::PlacedObject>& objects) {
  client::SceneSpec spec;
  spec.objects.reserve(objects.size());
  for (const furniture::PlacedObject& object : objects)
    spec.objects.push_back(ToObjectSpec(object));
  return spec;
}

}  // namespace samp::cli
