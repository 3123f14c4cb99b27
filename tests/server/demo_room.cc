#include "tests/server/demo_room.h"

#include <filesystem>
#include <utility>

#include "core/furniture/catalog.h"
#include "gtest/gtest.h"

namespace samp::server::testing {
namespace {

samp::v1::ObjectCategory ToProtoCategory(scene::ObjectCategory category) {
  switch (category) {
    case scene::ObjectCategory::kFloor:
      return samp::v1::OBJECT_CATEGORY_FLOOR;
    case scene::ObjectCategory::kWall:
      return samp::v1::OBJECT_CATEGORY_WALL;
    case scene::ObjectCategory::kObstacle:
      return samp::v1::OBJECT_CATEGORY_OBSTACLE;
    case scene::ObjectCategory::kChair:
      return samp::v1::OBJECT_CATEGORY_CHAIR;
    case scene::ObjectCategory::kArmchair:
      return samp::v1::OBJECT_CATEGORY_ARMCHAIR;
    case scene::ObjectCategory::kStool:
      return samp::v1::OBJECT_CATEGORY_STOOL;
    case scene::ObjectCategory::kBench:
      return samp::v1::OBJECT_CATEGORY_BENCH;
    case scene::ObjectCategory::kSofa:
      return samp::v1::OBJECT_CATEGORY_SOFA;
    case scene::ObjectCategory::kLShapedSofa:
      return samp::v1::OBJECT_CATEGORY_L_SHAPED_SOFA;
    case scene::ObjectCategory::kBed:
      return samp::v1::OBJECT_CATEGORY_BED;
    case scene::ObjectCategory::kTable:
      return samp::v1::OBJECT_CATEGORY_TABLE;
  }
  return samp::v1::OBJECT_CATEGORY_UNSPECIFIED;
}

samp::v1::SceneObject ToProto(const furniture::PlacedObject& object) {
  samp::v1::SceneObject out;
  out.set_id(object.id);
  out.set_category(ToProtoCategory(object.category));
  const geometry::Vec3 t = object.pose.translation();
  const geometry::Quat q(object.pose.rotation());
  samp::v1::Transform* transform = out.mutable_transform();
  transform->mutable_translation()->set_x(t.x());
  transform->mutable_translation()->set_y(t.y());
  transform->mutable_translation()->set_z(t.z());
  transform->mutable_rotation()->set_x(q.x());
  transform->mutable_rotation()->set_y(q.y());
  transform->mutable_rotation()->set_z(q.z());
  transform->mutable_rotation()->set_w(q.w());
  samp::v1::TriangleArrays* arrays = out.mutable_mesh()->mutable_triangles();
  for (const geometry::Vec3& v : object.local_mesh.vertices) {
    arrays->add_positions(v.x());
    arrays->add_positions(v.y());
    arrays->add_positions(v.z());
  }
  for (const auto& triangle : object.local_mesh.triangles) {
    for (uint32_t i : triangle) arrays->add_indices(i);
  }
  return out;
}

}  // namespace

const DemoRoom* LoadDemoRoom() {
  static const DemoRoom* room = []() -> const DemoRoom* {
    const std::string path(furniture::kDefaultCc0Library);
    if (!std::filesystem::exists(path)) return nullptr;
    absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog = furniture::Catalog::Open(path);
    EXPECT_TRUE(catalog.ok()) << catalog.status();
    if (!catalog.ok()) return nullptr;
    absl::StatusOr<std::vector<furniture::PlacedObject>> objects =
        furniture::BuildDemoRoom(**catalog);
    EXPECT_TRUE(objects.ok()) << objects.status();
    if (!objects.ok()) return nullptr;
    auto built = std::make_unique<DemoRoom>();
    built->objects = *std::move(objects);
    for (const furniture::PlacedObject& object : built->objects) {
      *built->request.add_objects() = ToProto(object);
    }
    absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
        scene::Scene::Build(furniture::ToObjectInputs(built->objects), scene::SceneBuildOptions());
    EXPECT_TRUE(scene.ok()) << scene.status();
    if (!scene.ok()) return nullptr;
    built->scene = *std::move(scene);
    return built.release();
  }();
  return room;
}

geometry::Aabb WorldBoundsOf(const DemoRoom& room, const std::string& id) {
  const scene::SceneObject* object = room.scene->FindObject(id);
  EXPECT_NE(object, nullptr) << id;
  return object == nullptr ? geometry::Aabb() : object->world_bounds;
}

}  // namespace samp::server::testing
