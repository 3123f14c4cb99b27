// The room files samp-motion-eval is run on (rooms/): they load from
// Debian's CC0 library, the held-out home holds exactly the held-out seats
// and beds, every seat and bed can be walked to from starts drawn as the
// tool draws them, and the demo room's file is the demo room. Skipped when
// the library (package sweethome3d-furniture) is not installed.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/furniture/seats.h"
#include "core/motion/world.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"
#include "gtest/gtest.h"
#include "studio/room_file.h"
#include "tools/motion_eval/starts.h"

namespace samp::motion_eval {
namespace {

using geometry::Vec3;

// samp-motion-eval's default agent (--agent_radius).
constexpr float kAgentRadius = 0.3f;

std::string RoomPath(const std::string& name) {
  return std::string(SAMP_SOURCE_DIR) + "/rooms/" + name;
}

class RoomFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(std::string(furniture::kDefaultCc0Library))) {
      GTEST_SKIP() << "no CC0 furniture library at " << furniture::kDefaultCc0Library;
    }
    auto catalog = furniture::Catalog::Open(std::string(furniture::kDefaultCc0Library));
    ASSERT_TRUE(catalog.ok()) << catalog.status();
    catalog_ = *std::move(catalog);
  }

  std::unique_ptr<const scene::Scene> Load(const std::string& name) {
    auto scene = studio::LoadRoomScene(RoomPath(name), *catalog_);
    EXPECT_TRUE(scene.ok()) << scene.status();
    return scene.ok() ? *std::move(scene) : nullptr;
  }

  // Every seat and bed of `scene` is reached, not partially, from five
  // starts drawn for it as samp-motion-eval draws them (seed 1).
  void ExpectEverySeatReachable(const scene::Scene& scene) {
    nav::AgentParams agent;
    agent.radius = kAgentRadius;
    auto navmesh = nav::NavMesh::Build(nav::NavInputFromScene(scene), agent);
    ASSERT_TRUE(navmesh.ok()) << navmesh.status();
    auto floor = motion::FloorMap::Build(scene);
    ASSERT_TRUE(floor.ok()) << floor.status();
    int seats = 0;
    for (const scene::SceneObject& object : scene.objects()) {
      if (!object.grid.has_value()) continue;
      ++seats;
      auto starts = DrawStarts(scene, **navmesh, **floor, FloorArea(scene), &object, 1, 5);
      ASSERT_TRUE(starts.ok()) << starts.status();
      for (const Start& s : *starts) {
        auto path = (*navmesh)->FindPath(Vec3(s.x, 0, s.z), object.world_bounds.Centre());
        ASSERT_TRUE(path.ok()) << path.status();
        EXPECT_FALSE(path->partial) << object.id << " from " << s.x << ", " << s.z;
      }
    }
    EXPECT_GT(seats, 0);
  }

  std::unique_ptr<furniture::Catalog> catalog_;
};

TEST_F(RoomFilesTest, HeldOutHomeHoldsTheHeldOutSeatsAndBeds) {
  const auto scene = Load("held_out_home.room");
  ASSERT_NE(scene, nullptr);
  // The catalog pieces of the seats and beds, from the file's records
  // ("piece ID CATEGORY SHORT_ID X Y Z YAW").
  std::ifstream in(RoomPath("held_out_home.room"));
  std::set<std::string> seats_and_beds;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string kind, id, category, short_id;
    if (!(fields >> kind >> id >> category >> short_id) || kind != "piece") continue;
    const scene::SceneObject* object = scene->FindObject(id);
    ASSERT_NE(object, nullptr) << id;
    if (object->grid.has_value()) seats_and_beds.insert(short_id);
  }
  const std::set<std::string> held_out(furniture::HeldOutIds().begin(),
                                       furniture::HeldOutIds().end());
  EXPECT_EQ(seats_and_beds, held_out);
}

TEST_F(RoomFilesTest, HeldOutHomeSeatsAndBedAreReachable) {
  const auto scene = Load("held_out_home.room");
  ASSERT_NE(scene, nullptr);
  ExpectEverySeatReachable(*scene);
}

TEST_F(RoomFilesTest, DemoRoomFileIsTheDemoRoom) {
  const auto from_file = Load("demo_room.room");
  ASSERT_NE(from_file, nullptr);
  auto room = furniture::BuildDemoRoom(*catalog_);
  ASSERT_TRUE(room.ok()) << room.status();
  auto built = scene::Scene::Build(furniture::ToObjectInputs(*room), scene::SceneBuildOptions{});
  ASSERT_TRUE(built.ok()) << built.status();
  ASSERT_EQ(from_file->objects().size(), (*built)->objects().size());
  for (size_t i = 0; i < from_file->objects().size(); ++i) {
    const scene::SceneObject& a = from_file->objects()[i];
    const scene::SceneObject& b = (*built)->objects()[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.category, b.category) << a.id;
    // The same world geometry, to the bit: the controller's figures on the
    // file are those on the built room.
    EXPECT_EQ(a.world_mesh.vertices, b.world_mesh.vertices) << a.id;
    EXPECT_EQ(a.world_mesh.triangles, b.world_mesh.triangles) << a.id;
  }
  ExpectEverySeatReachable(*from_file);
}

}  // namespace
}  // namespace samp::motion_eval
