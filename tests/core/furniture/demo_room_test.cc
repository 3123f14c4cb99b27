#include "core/furniture/demo_room.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/furniture/test_zip.h"

namespace samp::furniture {
namespace {

using geometry::Vec2;
using geometry::Vec3;
using scene::ObjectCategory;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

geometry::Aabb WorldBounds(const PlacedObject& object) {
  geometry::Aabb bounds;
  for (const Vec3& v : object.local_mesh.vertices) bounds.Extend(object.pose * v);
  return bounds;
}

bool IsFurniture(const PlacedObject& object) {
  return object.category != ObjectCategory::kFloor && object.category != ObjectCategory::kWall;
}

// Signed volume enclosed by a closed mesh; positive if its faces point out.
double SignedVolume(const scene::TriangleMesh& mesh) {
  double volume = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

// Distance in the floor plane from `p` to the x-z footprint of `box`.
float FootprintDistance(const Vec2& p, const geometry::Aabb& box) {
  const float dx = std::max({box.min.x() - p.x(), 0.0f, p.x() - box.max.x()});
  const float dz = std::max({box.min.z() - p.y(), 0.0f, p.y() - box.max.z()});
  return std::hypot(dx, dz);
}

// Which objects a disc of `radius` can walk up to from the room's centre:
// a flood fill over 5 cm cells whose centres keep `radius` from every
// furniture footprint and from the walls. An object counts as reached when a
// reached cell lies within `radius` + 10 cm of its footprint.
std::set<std::string> ReachableFromCentre(const std::vector<PlacedObject>& room, float radius) {
  constexpr float kCell = 0.05f;
  const int nx = static_cast<int>(std::lround(kDemoRoomWidth / kCell));
  const int nz = static_cast<int>(std::lround(kDemoRoomDepth / kCell));
  std::vector<geometry::Aabb> footprints;
  std::vector<const PlacedObject*> furniture;
  for (const PlacedObject& object : room) {
    if (!IsFurniture(object)) continue;
    footprints.push_back(WorldBounds(object));
    furniture.push_back(&object);
  }
  auto centre_of = [&](int i, int k) {
    return Vec2(-kDemoRoomWidth / 2 + (i + 0.5f) * kCell, -kDemoRoomDepth / 2 + (k + 0.5f) * kCell);
  };
  auto free = [&](int i, int k) {
    const Vec2 p = centre_of(i, k);
    if (std::abs(p.x()) > kDemoRoomWidth / 2 - radius) return false;
    if (std::abs(p.y()) > kDemoRoomDepth / 2 - radius) return false;
    for (const geometry::Aabb& f : footprints) {
      if (FootprintDistance(p, f) < radius) return false;
    }
    return true;
  };
  std::vector<char> seen(static_cast<size_t>(nx) * nz, 0);
  std::deque<std::pair<int, int>> queue;
  const int ci = nx / 2, ck = nz / 2;
  if (!free(ci, ck)) return {};
  seen[static_cast<size_t>(ci) * nz + ck] = 1;
  queue.emplace_back(ci, ck);
  std::set<std::string> reached;
  while (!queue.empty()) {
    const auto [i, k] = queue.front();
    queue.pop_front();
    const Vec2 p = centre_of(i, k);
    for (size_t f = 0; f < footprints.size(); ++f) {
      if (FootprintDistance(p, footprints[f]) <= radius + 0.1f) reached.insert(furniture[f]->id);
    }
    const int di[] = {1, -1, 0, 0}, dk[] = {0, 0, 1, -1};
    for (int n = 0; n < 4; ++n) {
      const int a = i + di[n], b = k + dk[n];
      if (a < 0 || b < 0 || a >= nx || b >= nz) continue;
      char& s = seen[static_cast<size_t>(a) * nz + b];
      if (s || !free(a, b)) continue;
      s = 1;
      queue.emplace_back(a, b);
    }
  }
  return reached;
}

class DemoRoomTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::ifstream(std::string(kDefaultCc0Library)).good()) return;
    absl::StatusOr<std::unique_ptr<Catalog>> catalog =
        Catalog::Open(std::string(kDefaultCc0Library));
    ASSERT_TRUE(catalog.ok()) << catalog.status();
    catalog_ = std::move(catalog).value().release();
    const auto start = std::chrono::steady_clock::now();
    absl::StatusOr<std::vector<PlacedObject>> room = BuildDemoRoom(*catalog_);
    build_seconds_ = SecondsSince(start);
    ASSERT_TRUE(room.ok()) << room.status();
    room_ = new std::vector<PlacedObject>(*std::move(room));
  }
  static void TearDownTestSuite() {
    delete room_;
    delete catalog_;
    room_ = nullptr;
    catalog_ = nullptr;
  }
  void SetUp() override {
    if (catalog_ == nullptr) GTEST_SKIP() << kDefaultCc0Library << " is not installed";
    ASSERT_NE(room_, nullptr);
  }
  static const PlacedObject& Get(const std::string& id) {
    for (const PlacedObject& object : *room_) {
      if (object.id == id) return object;
    }
    ADD_FAILURE() << "no object " << id;
    return room_->front();
  }

  static const Catalog* catalog_;
  static const std::vector<PlacedObject>* room_;
  static double build_seconds_;
};
const Catalog* DemoRoomTest::catalog_ = nullptr;
const std::vector<PlacedObject>* DemoRoomTest::room_ = nullptr;
double DemoRoomTest::build_seconds_ = 0;

TEST_F(DemoRoomTest, HasTheListedObjects) {
  std::vector<std::string> ids;
  std::map<ObjectCategory, int> count;
  for (const PlacedObject& object : *room_) {
    ids.push_back(object.id);
    ++count[object.category];
  }
  EXPECT_THAT(
      ids, UnorderedElementsAre("floor", "wall_north", "wall_south", "wall_west", "wall_east",
                                "corner_sofa", "sofa", "plant", "shelves", "bookcase", "bed",
                                "bedside_table", "dining_table", "chair_1", "chair_2", "chair_3"));
  EXPECT_EQ(count[ObjectCategory::kFloor], 1);
  EXPECT_EQ(count[ObjectCategory::kWall], 4);
  EXPECT_EQ(count[ObjectCategory::kSofa], 1);
  EXPECT_EQ(count[ObjectCategory::kLShapedSofa], 1);
  EXPECT_EQ(count[ObjectCategory::kChair], 3);
  EXPECT_EQ(count[ObjectCategory::kBed], 1);
  EXPECT_EQ(count[ObjectCategory::kTable], 2);
  EXPECT_EQ(count[ObjectCategory::kObstacle], 3);
  EXPECT_EQ(Get("corner_sofa").catalog_id, "sofa");
  EXPECT_EQ(Get("bed").catalog_id, "bed2");
  EXPECT_EQ(Get("floor").catalog_id, "");
}

TEST_F(DemoRoomTest, UsesOnlyTheCc0LibraryWithoutItsCcByPieces) {
  for (const PlacedObject& object : *room_) {
    if (object.catalog_id.empty()) continue;
    EXPECT_NE(catalog_->Find(object.catalog_id), nullptr) << object.id;
    EXPECT_NE(object.catalog_id, "winchesterArmchair");
    EXPECT_NE(object.catalog_id, "winchesterSofa");
  }
}

TEST_F(DemoRoomTest, FloorTopIsAtZeroAndCoversTheRoom) {
  const geometry::Aabb floor = WorldBounds(Get("floor"));
  EXPECT_NEAR(floor.max.y(), 0.0f, 1e-6f);
  EXPECT_NEAR(floor.min.y(), -kDemoFloorThickness, 1e-6f);
  EXPECT_LE(floor.min.x(), -kDemoRoomWidth / 2);
  EXPECT_GE(floor.max.x(), kDemoRoomWidth / 2);
  EXPECT_LE(floor.min.z(), -kDemoRoomDepth / 2);
  EXPECT_GE(floor.max.z(), kDemoRoomDepth / 2);
}

TEST_F(DemoRoomTest, WallsEncloseTheInterior) {
  const float hx = kDemoRoomWidth / 2, hz = kDemoRoomDepth / 2;
  const geometry::Aabb north = WorldBounds(Get("wall_north"));
  const geometry::Aabb south = WorldBounds(Get("wall_south"));
  const geometry::Aabb west = WorldBounds(Get("wall_west"));
  const geometry::Aabb east = WorldBounds(Get("wall_east"));
  EXPECT_NEAR(north.max.z(), -hz, 1e-5f);
  EXPECT_NEAR(south.min.z(), hz, 1e-5f);
  EXPECT_NEAR(west.max.x(), -hx, 1e-5f);
  EXPECT_NEAR(east.min.x(), hx, 1e-5f);
  for (const geometry::Aabb& wall : {north, south, west, east}) {
    EXPECT_NEAR(wall.min.y(), 0.0f, 1e-6f);
    EXPECT_NEAR(wall.max.y(), kDemoWallHeight, 1e-5f);
    EXPECT_NEAR(std::min(wall.Size().x(), wall.Size().z()), kDemoWallThickness, 1e-5f);
  }
  // The long walls reach over the corners, so the enclosure has no gap.
  EXPECT_LE(north.min.x(), west.min.x() + 1e-5f);
  EXPECT_GE(north.max.x(), east.max.x() - 1e-5f);
  EXPECT_LE(west.min.z(), north.max.z() + 1e-5f);
  EXPECT_GE(west.max.z(), south.min.z() - 1e-5f);
}

TEST_F(DemoRoomTest, GeneratedBoxesAreClosedAndFaceOutward) {
  for (const char* id : {"floor", "wall_north", "wall_west"}) {
    const scene::TriangleMesh& mesh = Get(id).local_mesh;
    const Vec3 size = mesh.Bounds().Size();
    EXPECT_NEAR(SignedVolume(mesh), size.prod(), 1e-4 * size.prod()) << id;
  }
}

TEST_F(DemoRoomTest, EveryPieceStandsOnTheFloorInsideTheWalls) {
  for (const PlacedObject& object : *room_) {
    if (!IsFurniture(object)) continue;
    const geometry::Aabb b = WorldBounds(object);
    EXPECT_GE(b.min.x(), -kDemoRoomWidth / 2) << object.id;
    EXPECT_LE(b.max.x(), kDemoRoomWidth / 2) << object.id;
    EXPECT_GE(b.min.z(), -kDemoRoomDepth / 2) << object.id;
    EXPECT_LE(b.max.z(), kDemoRoomDepth / 2) << object.id;
    EXPECT_NEAR(b.min.y(), 0.0f, 1e-5f) << object.id;
    EXPECT_LT(b.max.y(), kDemoWallHeight) << object.id;
  }
}

TEST_F(DemoRoomTest, NoTwoFootprintsOverlap) {
  std::vector<std::pair<std::string, geometry::Aabb>> pieces;
  for (const PlacedObject& object : *room_) {
    if (IsFurniture(object)) pieces.emplace_back(object.id, WorldBounds(object));
  }
  for (size_t a = 0; a < pieces.size(); ++a) {
    for (size_t b = a + 1; b < pieces.size(); ++b) {
      const geometry::Aabb& p = pieces[a].second;
      const geometry::Aabb& q = pieces[b].second;
      const bool apart = p.max.x() <= q.min.x() || q.max.x() <= p.min.x() ||
                         p.max.z() <= q.min.z() || q.max.z() <= p.min.z();
      EXPECT_TRUE(apart) << pieces[a].first << " overlaps " << pieces[b].first;
    }
  }
}

TEST_F(DemoRoomTest, PiecesKeepTheirCatalogSizeAndTurnByQuarterTurns) {
  for (const PlacedObject& object : *room_) {
    if (object.catalog_id.empty()) continue;
    const CatalogEntry* entry = catalog_->Find(object.catalog_id);
    ASSERT_NE(entry, nullptr);
    const Vec3 size = object.local_mesh.Bounds().Size();
    EXPECT_NEAR(size.x(), entry->width, 1e-3f) << object.id;
    EXPECT_NEAR(size.y(), entry->height, 1e-3f) << object.id;
    EXPECT_NEAR(size.z(), entry->depth, 1e-3f) << object.id;
    const Eigen::Matrix3f r = object.pose.linear();
    EXPECT_NEAR(std::abs(r(0, 0)) + std::abs(r(0, 2)), 1.0f, 1e-5f) << object.id;
    EXPECT_TRUE(r.col(1).isApprox(Vec3::UnitY())) << object.id;
  }
}

TEST_F(DemoRoomTest, SeatsFaceTheirTableAndTheBedHeadIsAtTheWall) {
  const Vec3 table = WorldBounds(Get("dining_table")).Centre();
  for (const char* id : {"chair_1", "chair_2", "chair_3"}) {
    const PlacedObject& chair = Get(id);
    const Vec3 front = chair.pose.linear() * Vec3::UnitZ();
    const Vec3 to_table = table - chair.pose.translation();
    EXPECT_GT(front.dot(to_table.normalized()), 0.9f) << id;
  }
  // The bed's head (-Z in the model) points at the east wall.
  EXPECT_TRUE((Get("bed").pose.linear() * -Vec3::UnitZ()).isApprox(Vec3::UnitX(), 1e-5f));
}

TEST_F(DemoRoomTest, EverySeatAndTheBedIsReachableFromTheCentre) {
  const std::set<std::string> reached = ReachableFromCentre(*room_, 0.25f);
  for (const PlacedObject& object : *room_) {
    if (scene::IsInteractable(object.category)) {
      EXPECT_TRUE(reached.count(object.id)) << object.id << " cannot be reached";
    }
  }
}

TEST_F(DemoRoomTest, CorridorsAreWideEnoughForAWideCharacter) {
  // A 0.9 m wide body (radius 0.45) still gets to every seat and the bed.
  const std::set<std::string> reached = ReachableFromCentre(*room_, 0.45f);
  for (const PlacedObject& object : *room_) {
    if (scene::IsInteractable(object.category)) {
      EXPECT_TRUE(reached.count(object.id)) << object.id << " cannot be reached";
    }
  }
}

TEST_F(DemoRoomTest, StaysWithinTheTriangleBudget) {
  size_t triangles = 0;
  for (const PlacedObject& object : *room_) triangles += object.local_mesh.triangles.size();
  std::cout << "[demo room] " << room_->size() << " objects, " << triangles
            << " triangles, BuildDemoRoom " << build_seconds_ * 1e3 << " ms\n";
  EXPECT_LE(triangles, 120'000u);
  EXPECT_GE(triangles, 20'000u);
}

TEST_F(DemoRoomTest, IsDeterministic) {
  absl::StatusOr<std::vector<PlacedObject>> again = BuildDemoRoom(*catalog_);
  ASSERT_TRUE(again.ok()) << again.status();
  ASSERT_EQ(again->size(), room_->size());
  for (size_t i = 0; i < room_->size(); ++i) {
    const PlacedObject& a = (*room_)[i];
    const PlacedObject& b = (*again)[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.category, b.category);
    EXPECT_EQ(a.local_mesh.vertices, b.local_mesh.vertices) << a.id;
    EXPECT_EQ(a.local_mesh.triangles, b.local_mesh.triangles) << a.id;
    EXPECT_TRUE(a.pose.matrix() == b.pose.matrix()) << a.id;
  }
}

TEST_F(DemoRoomTest, ToObjectInputsKeepsEverything) {
  const std::vector<scene::ObjectInput> inputs = ToObjectInputs(*room_);
  ASSERT_EQ(inputs.size(), room_->size());
  for (size_t i = 0; i < inputs.size(); ++i) {
    EXPECT_EQ(inputs[i].id, (*room_)[i].id);
    EXPECT_EQ(inputs[i].category, (*room_)[i].category);
    EXPECT_EQ(inputs[i].local_mesh.vertices, (*room_)[i].local_mesh.vertices);
    EXPECT_EQ(inputs[i].local_mesh.triangles, (*room_)[i].local_mesh.triangles);
    EXPECT_TRUE(inputs[i].pose.matrix() == (*room_)[i].pose.matrix());
  }
}

// BuildDemoScene: the room as the studio, the controller's tests and
// samp-motion-eval build it.
TEST_F(DemoRoomTest, BuildsASceneWithGridsOnEveryInteractable) {
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene = BuildDemoScene();
  const double seconds = SecondsSince(start);
  ASSERT_TRUE(scene.ok()) << scene.status();
  std::cout << "[demo room] Scene::Build " << seconds * 1e3 << " ms, " << (*scene)->triangle_count()
            << " triangles after repair, " << (*scene)->MemoryBytes() / (1 << 20) << " MiB\n";
  ASSERT_EQ((*scene)->objects().size(), room_->size());
  int interactable = 0;
  for (const scene::SceneObject& object : (*scene)->objects()) {
    EXPECT_EQ(object.grid.has_value(), scene::IsInteractable(object.category)) << object.id;
    interactable += scene::IsInteractable(object.category);
  }
  EXPECT_EQ(interactable, 6);  // sofa, corner sofa, three chairs, bed
  // Every grid is over the piece's catalog frame turned by its pose (front
  // +Z), the frame the shipped models were trained in, though it is found
  // from the geometry (scene::FindObjectFrame).
  for (const scene::SceneObject& object : (*scene)->objects()) {
    if (!object.grid.has_value()) continue;
    SCOPED_TRACE(object.id);
    const geometry::Rigid& box = object.grid->box_to_world();
    const Vec3 forward = box.linear().col(2), catalog_forward = object.pose.linear().col(2);
    EXPECT_GT(forward.dot(catalog_forward), std::cos(3.0f * static_cast<float>(M_PI) / 180));
    EXPECT_LT((box.translation() - object.pose * object.local_bounds.Centre()).norm(), 0.015f);
    EXPECT_LT(
        (object.grid->half_extents() - 0.5f * object.local_bounds.Size()).cwiseAbs().maxCoeff(),
        0.01f);
  }
  // The pieces are where their poses put them; the middle of the room is free.
  const scene::SceneObject* bed = (*scene)->FindObject("bed");
  ASSERT_NE(bed, nullptr);
  const PlacedObject& placed_bed = Get("bed");
  EXPECT_LT((*scene)->SurfaceDistance(placed_bed.pose * placed_bed.local_mesh.vertices[0]), 1e-3f);
  EXPECT_GT((*scene)->SurfaceDistance(Vec3(0, 1.0f, 0)), 1.0f);
  EXPECT_LT((*scene)->occupancy().Sample(Vec3(0, 1.0f, 0)), 0.01f);
}

TEST(DemoRoomErrorsTest, MissingModelIsNotFound) {
  const std::string path = testing::TempPath("lib.sh3f");
  testing::WriteZip(path, {{"PluginFurnitureCatalog.properties",
                            "id#1=L#crate\nname#1=Crate\ncategory#1=Misc\nmodel#1=/c.obj\n"
                            "width#1=60\ndepth#1=60\nheight#1=60\n"},
                           {"c.obj",
                            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n"
                            "f 2 3 4\nf 3 1 4\n"}});
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(path);
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  absl::StatusOr<std::vector<PlacedObject>> room = BuildDemoRoom(**catalog);
  EXPECT_EQ(room.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(room.status().message(), HasSubstr("'sofa'"));
}

}  // namespace
}  // namespace samp::furniture
