// Procedurally furnished rooms over a small hand-built library of boxes
// shaped like chairs, a sofa, a stool, a bed, a table and a cabinet:
// determinism per seed, variety across seeds, no overlapping pieces, every
// listed goal reachable on the navmesh, the train/test split, required
// items and categories, and the studio targets made from goals.
#include "studio/rooms.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/furniture/catalog.h"
#include "core/furniture/seats.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/studio/cc0_library.h"

namespace samp::studio {
namespace {

using furniture::FurnitureItem;
using furniture::FurnitureLibrary;
using furniture::GoalAction;
using furniture::InteractionGoal;
using geometry::Vec2;
using geometry::Vec3;
using scene::ObjectCategory;
using ::testing::HasSubstr;

FurnitureItem Item(std::string id, ObjectCategory category, std::vector<scene::TriangleMesh> parts,
                   std::vector<InteractionGoal> goals, bool held_out) {
  FurnitureItem item;
  item.short_id = id;
  item.name = id;
  item.category = category;
  for (const scene::TriangleMesh& part : parts) item.mesh.Append(part);
  item.bounds = item.mesh.Bounds();
  item.goals = std::move(goals);
  item.held_out = held_out;
  return item;
}

InteractionGoal Sit(const Vec3& position, float surface, bool any_direction = false) {
  InteractionGoal g;
  g.action = GoalAction::kSit;
  g.position = position;
  g.forward = Vec3::UnitZ();
  g.surface_height = surface;
  g.any_direction = any_direction;
  return g;
}

// A chair of seat height `seat`: a solid seat block, the back at -Z.
FurnitureItem Chair(std::string id, float half_width, float seat, bool held_out) {
  return Item(std::move(id), ObjectCategory::kChair,
              {scene::BoxMesh(Vec3(-half_width, 0, -0.22f), Vec3(half_width, seat, 0.22f)),
               scene::BoxMesh(Vec3(-half_width, 0, -0.22f), Vec3(half_width, 0.9f, -0.16f))},
              {Sit(Vec3(0, seat + 0.1f, 0.0f), seat)}, held_out);
}

// A three-seat sofa with a back at -Z, also a lying place along +X.
FurnitureItem Sofa() {
  InteractionGoal lie;
  lie.action = GoalAction::kLie;
  lie.position = Vec3(0.0f, 0.55f, 0.1f);
  lie.forward = Vec3::UnitX();
  lie.surface_height = 0.45f;
  lie.head_room = 0.9f;
  lie.foot_room = 0.9f;
  return Item("sofa", ObjectCategory::kSofa,
              {scene::BoxMesh(Vec3(-1.0f, 0, -0.45f), Vec3(1.0f, 0.45f, 0.45f)),
               scene::BoxMesh(Vec3(-1.0f, 0, -0.45f), Vec3(1.0f, 0.85f, -0.25f))},
              {Sit(Vec3(-0.6f, 0.55f, 0.05f), 0.45f), Sit(Vec3(0, 0.55f, 0.05f), 0.45f),
               Sit(Vec3(0.6f, 0.55f, 0.05f), 0.45f), lie},
              /*held_out=*/false);
}

// A bed with its headboard at -Z; lying toward the head.
FurnitureItem Bed() {
  InteractionGoal lie;
  lie.action = GoalAction::kLie;
  lie.position = Vec3(0.0f, 0.6f, 0.1f);
  lie.forward = -Vec3::UnitZ();
  lie.surface_height = 0.5f;
  lie.head_room = 1.0f;
  lie.foot_room = 0.9f;
  return Item("bed", ObjectCategory::kBed,
              {scene::BoxMesh(Vec3(-0.7f, 0, -1.0f), Vec3(0.7f, 0.5f, 1.0f)),
               scene::BoxMesh(Vec3(-0.7f, 0, -1.0f), Vec3(0.7f, 1.0f, -0.92f))},
              {lie}, /*held_out=*/false);
}

FurnitureLibrary TestLibrary() {
  FurnitureLibrary library;
  library.items.push_back(Chair("chair_a", 0.22f, 0.45f, /*held_out=*/false));
  library.items.push_back(Chair("chair_b", 0.25f, 0.48f, /*held_out=*/true));
  library.items.push_back(Sofa());
  library.items.push_back(Item("stool", ObjectCategory::kStool,
                               {scene::BoxMesh(Vec3(-0.17f, 0, -0.17f), Vec3(0.17f, 0.65f, 0.17f))},
                               {Sit(Vec3(0, 0.75f, 0), 0.65f, /*any_direction=*/true)},
                               /*held_out=*/true));
  library.items.push_back(Bed());
  library.items.push_back(Item("table", ObjectCategory::kTable,
                               {scene::BoxMesh(Vec3(-0.6f, 0, -0.4f), Vec3(0.6f, 0.75f, 0.4f))}, {},
                               false));
  library.items.push_back(Item("cabinet", ObjectCategory::kObstacle,
                               {scene::BoxMesh(Vec3(-0.4f, 0, -0.2f), Vec3(0.4f, 1.8f, 0.2f))}, {},
                               false));
  // Too small to stand on the floor: never clutter.
  library.items.push_back(Item("cup", ObjectCategory::kObstacle,
                               {scene::BoxMesh(Vec3(-0.04f, 0, -0.04f), Vec3(0.04f, 0.1f, 0.04f))},
                               {}, false));
  // A chair whose goals were not found: kept as an obstacle.
  FurnitureItem broken = Chair("broken_chair", 0.22f, 0.45f, false);
  broken.goals.clear();
  broken.goal_failure = "no seat surface";
  library.items.push_back(broken);
  return library;
}

const FurnitureLibrary& Library() {
  static const FurnitureLibrary* library = new FurnitureLibrary(TestLibrary());
  return *library;
}

Room Generate(uint64_t seed, const RoomOptions& options = {}) {
  absl::StatusOr<Room> room = GenerateRoom(Library(), seed, options);
  EXPECT_TRUE(room.ok()) << "seed " << seed << ": " << room.status();
  return room.ok() ? std::move(*room) : Room{};
}

RoomOptions AnySplit() {
  RoomOptions options;
  options.split = ItemSplit::kAny;
  return options;
}

std::vector<const RoomPiece*> AllPieces(const Room& room) {
  std::vector<const RoomPiece*> pieces;
  for (const RoomPiece& p : room.interactables) pieces.push_back(&p);
  for (const RoomPiece& p : room.clutter) pieces.push_back(&p);
  return pieces;
}

// The footprint corners of a piece: its item's bounds placed by its pose.
std::vector<Vec2> Corners(const RoomPiece& piece) {
  const geometry::Aabb& b = Library().items[piece.item_index].bounds;
  std::vector<Vec2> corners;
  for (float x : {b.min.x(), b.max.x()}) {
    for (float z : {b.min.z(), b.max.z()}) {
      const Vec3 w = piece.pose * Vec3(x, 0, z);
      corners.emplace_back(w.x(), w.z());
    }
  }
  return corners;
}

// Gap between two convex polygons' projections on the edge normals of
// both (the separating axis theorem: > 0 iff they are apart by it).
float Separation(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  float best = -geometry::kInfinity;
  for (const std::vector<Vec2>* poly : {&a, &b}) {
    // Corners come as (min x, min z), (min x, max z), (max x, min z), (max x, max z).
    const Vec2 edges[] = {(*poly)[1] - (*poly)[0], (*poly)[2] - (*poly)[0]};
    for (const Vec2& e : edges) {
      const Vec2 axis = Vec2(-e.y(), e.x()).normalized();
      float a_min = geometry::kInfinity, a_max = -geometry::kInfinity;
      float b_min = geometry::kInfinity, b_max = -geometry::kInfinity;
      for (const Vec2& p : a) {
        a_min = std::min(a_min, p.dot(axis));
        a_max = std::max(a_max, p.dot(axis));
      }
      for (const Vec2& p : b) {
        b_min = std::min(b_min, p.dot(axis));
        b_max = std::max(b_max, p.dot(axis));
      }
      best = std::max(best, std::max(b_min - a_max, a_min - b_max));
    }
  }
  return best;
}

bool SameRoom(const Room& a, const Room& b) {
  if (a.width != b.width || a.depth != b.depth || a.start != b.start ||
      a.inputs.size() != b.inputs.size() || a.free_points != b.free_points ||
      a.interactables.size() != b.interactables.size()) {
    return false;
  }
  for (size_t i = 0; i < a.inputs.size(); ++i) {
    if (a.inputs[i].id != b.inputs[i].id ||
        !a.inputs[i].pose.matrix().isApprox(b.inputs[i].pose.matrix(), 0.0f)) {
      return false;
    }
  }
  for (size_t i = 0; i < a.interactables.size(); ++i) {
    const auto& ga = a.interactables[i].goals;
    const auto& gb = b.interactables[i].goals;
    if (ga.size() != gb.size()) return false;
    for (size_t g = 0; g < ga.size(); ++g) {
      if (ga[g].position != gb[g].position || ga[g].forward != gb[g].forward ||
          ga[g].stand_point != gb[g].stand_point || ga[g].edges.size() != gb[g].edges.size()) {
        return false;
      }
    }
  }
  return true;
}

TEST(GenerateRoomTest, IsDeterministicPerSeed) {
  const Room a = Generate(11, AnySplit());
  const Room b = Generate(11, AnySplit());
  EXPECT_TRUE(SameRoom(a, b));
}

TEST(GenerateRoomTest, DiffersAcrossSeeds) {
  std::set<float> widths;
  std::set<std::string> layouts;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const Room room = Generate(seed, AnySplit());
    widths.insert(room.width);
    std::string layout;
    for (const RoomPiece* p : AllPieces(room)) layout += p->short_id + ",";
    layouts.insert(layout);
  }
  EXPECT_EQ(widths.size(), 4u);
  EXPECT_GE(layouts.size(), 2u);
}

TEST(GenerateRoomTest, RoomSizeAndCountsFollowOptions) {
  RoomOptions options = AnySplit();
  options.min_width = options.max_width = 6.0f;
  options.min_depth = options.max_depth = 5.0f;
  options.min_interactables = options.max_interactables = 2;
  options.min_clutter = options.max_clutter = 2;
  const Room room = Generate(3, options);
  EXPECT_EQ(room.width, 6.0f);
  EXPECT_EQ(room.depth, 5.0f);
  EXPECT_GE(room.interactables.size(), 1u);
  EXPECT_LE(room.interactables.size(), 2u);
  EXPECT_LE(room.clutter.size(), 2u);
  // Shell first, then one input per piece.
  ASSERT_GE(room.inputs.size(), 5u);
  EXPECT_EQ(room.inputs[0].id, "floor");
  EXPECT_EQ(room.inputs[0].category, ObjectCategory::kFloor);
  EXPECT_EQ(room.inputs.size(), 5 + room.interactables.size() + room.clutter.size());
  ASSERT_NE(room.scene, nullptr);
  EXPECT_EQ(room.scene->objects().size(), room.inputs.size());
  for (const RoomPiece* p : AllPieces(room)) EXPECT_NE(room.scene->FindObject(p->id), nullptr);
}

TEST(GenerateRoomTest, PiecesDoNotOverlapAndStayInside) {
  const RoomOptions options = AnySplit();
  for (uint64_t seed = 20; seed < 26; ++seed) {
    const Room room = Generate(seed, options);
    const std::vector<const RoomPiece*> pieces = AllPieces(room);
    for (size_t i = 0; i < pieces.size(); ++i) {
      for (const Vec2& c : Corners(*pieces[i])) {
        EXPECT_LE(std::fabs(c.x()), room.width / 2 - options.wall_gap + 1e-3f) << pieces[i]->id;
        EXPECT_LE(std::fabs(c.y()), room.depth / 2 - options.wall_gap + 1e-3f) << pieces[i]->id;
      }
      for (size_t j = i + 1; j < pieces.size(); ++j) {
        EXPECT_GE(Separation(Corners(*pieces[i]), Corners(*pieces[j])), options.piece_gap - 1e-3f)
            << "seed " << seed << ": " << pieces[i]->id << " and " << pieces[j]->id;
      }
    }
  }
}

TEST(GenerateRoomTest, EveryListedGoalIsReachable) {
  const RoomOptions options = AnySplit();
  int goals = 0, lie_goals = 0;
  for (uint64_t seed = 30; seed < 36; ++seed) {
    const Room room = Generate(seed, options);
    ASSERT_NE(room.navmesh, nullptr);
    ASSERT_FALSE(room.interactables.empty());
    auto check = [&](const Vec2& stand, const Vec2& approach, const std::string& what) {
      absl::StatusOr<nav::Path> path = room.navmesh->FindPath(
          Vec3(room.start.x(), 0, room.start.y()), Vec3(stand.x(), 0, stand.y()));
      ASSERT_TRUE(path.ok()) << what << ": " << path.status();
      EXPECT_FALSE(path->partial) << what;
      const Vec2 end(path->waypoints.back().x(), path->waypoints.back().z());
      EXPECT_LE((end - stand).norm(), options.max_approach_gap + 1e-4f) << what;
      EXPECT_LE((end - approach).norm(), 1e-4f) << what;
    };
    for (const RoomPiece& piece : room.interactables) {
      ASSERT_FALSE(piece.goals.empty()) << piece.id;
      EXPECT_TRUE(scene::IsInteractable(piece.category));
      const FurnitureItem& item = Library().items[piece.item_index];
      EXPECT_EQ(item.short_id, piece.short_id);
      for (const RoomGoal& goal : piece.goals) {
        ++goals;
        const InteractionGoal& local = item.goals[goal.goal_index];
        EXPECT_TRUE(goal.position.isApprox(piece.pose * local.position, 1e-5f));
        EXPECT_NEAR(goal.forward.y(), 0.0f, 1e-6f);
        EXPECT_NEAR(goal.forward.norm(), 1.0f, 1e-5f);
        if (!local.any_direction) {
          EXPECT_TRUE(goal.forward.isApprox(piece.pose.linear() * local.forward, 1e-5f));
        }
        const std::string what =
            absl::StrCat("seed ", seed, " ", piece.id, " goal ", goal.goal_index);
        if (goal.action == GoalAction::kSit) {
          // In front of the pelvis, along the facing.
          const Vec2 d = goal.stand_point - Vec2(goal.position.x(), goal.position.z());
          EXPECT_GT(d.dot(Vec2(goal.forward.x(), goal.forward.z())), 0.9f * d.norm());
          check(goal.stand_point, goal.approach_point, what);
        } else {
          ++lie_goals;
          ASSERT_FALSE(goal.edges.empty()) << what;
          for (const EdgeSeat& edge : goal.edges) {
            EXPECT_NEAR(edge.position.y(), local.surface_height + options.edge_height, 1e-5f);
            EXPECT_NEAR(edge.forward.dot(goal.forward), 0.0f, 1e-5f);
            check(edge.stand_point, edge.approach_point, what + " edge");
          }
        }
      }
    }
  }
  EXPECT_GT(goals, 6);
  EXPECT_GT(lie_goals, 0);
}

// The seated body (from behind the torso to past the knees, the arms'
// reach to either side) has room: a stool in a corner has room for the
// seat, not for the shoulders. Small crowded rooms put seats in corners.
TEST(GenerateRoomTest, TheSeatedBodyStaysInsideTheWallsAndOffOtherPieces) {
  RoomOptions options = AnySplit();
  options.min_width = options.min_depth = 2.6f;
  options.max_width = options.max_depth = 3.2f;
  options.min_interactables = options.max_interactables = 4;
  options.max_clutter = 2;
  options.wall_share = 0.8f;
  int sit_goals = 0;
  for (uint64_t seed = 100; seed < 140; ++seed) {
    absl::StatusOr<Room> room = GenerateRoom(Library(), seed, options);
    if (!room.ok()) continue;  // a crowded layout may find no reachable goal
    const std::vector<const RoomPiece*> pieces = AllPieces(*room);
    for (const RoomPiece& piece : room->interactables) {
      for (const RoomGoal& goal : piece.goals) {
        if (goal.action != GoalAction::kSit) continue;
        ++sit_goals;
        const Vec2 pelvis(goal.position.x(), goal.position.z());
        const Vec2 ahead = Vec2(goal.forward.x(), goal.forward.z()).normalized();
        const Vec2 side(ahead.y(), -ahead.x());
        std::vector<Vec2> body;
        for (float a : {-0.15f, 0.5f}) {
          for (float b : {-0.25f, 0.25f}) body.push_back(pelvis + a * ahead + b * side);
        }
        const std::string what = absl::StrCat("seed ", seed, " ", piece.id);
        for (const Vec2& c : body) {
          EXPECT_LE(std::fabs(c.x()), room->width / 2 + 1e-3f) << what;
          EXPECT_LE(std::fabs(c.y()), room->depth / 2 + 1e-3f) << what;
        }
        for (const RoomPiece* other : pieces) {
          if (other->id == piece.id) continue;
          EXPECT_GE(Separation(body, Corners(*other)), -1e-3f) << what << " and " << other->id;
        }
      }
    }
  }
  EXPECT_GT(sit_goals, 40);
}

// A deep seat's stand point lies beyond its front edge (0.15 m past it),
// not under its cushion where the thigh rule alone would put it.
TEST(SitStandPointTest, StandsBeyondADeepSeatsFront) {
  const FurnitureItem sofa = Sofa();  // seat front at z = 0.45, goals at z = 0.05
  const geometry::Rigid pose = geometry::YawTranslation(0.0f, Vec3(1.0f, 0.0f, 2.0f));
  RoomOptions options;
  const Vec2 stand = SitStandPoint(sofa, 0, pose, Vec3::UnitZ(), options);
  EXPECT_NEAR(stand.x(), 1.0f - 0.6f, 1e-5f);
  EXPECT_NEAR(stand.y(), 2.0f + 0.05f + 0.42f + 0.15f, 0.021f);
  // The test chair's solid block reaches 0.22 m ahead of its goal: past
  // the thigh rule's 0.32 m only by the 0.15 m margin.
  const FurnitureItem chair = Chair("c", 0.22f, 0.45f, false);
  const Vec2 chair_stand =
      SitStandPoint(chair, 0, geometry::Rigid::Identity(), Vec3::UnitZ(), options);
  EXPECT_NEAR(chair_stand.y(), 0.24f + 0.15f, 0.021f);
  EXPECT_GT(chair_stand.y(), StandDistance(options.thigh_length, 0.45f));
}

TEST(GenerateRoomTest, SofaIsNeverLainOnFromBehindItsBack) {
  RoomOptions options = AnySplit();
  options.required_items = {"sofa"};
  int sofas = 0;
  for (uint64_t seed = 40; seed < 44; ++seed) {
    const Room room = Generate(seed, options);
    for (const RoomPiece& piece : room.interactables) {
      if (piece.short_id != "sofa") continue;
      ++sofas;
      const Vec3 front = piece.pose.linear() * Vec3::UnitZ();
      for (const RoomGoal& goal : piece.goals) {
        for (const EdgeSeat& edge : goal.edges) EXPECT_GT(edge.forward.dot(front), 0.99f);
        EXPECT_LE(goal.edges.size(), 1u);
      }
    }
  }
  EXPECT_GE(sofas, 4);
}

TEST(GenerateRoomTest, SplitIsRespected) {
  RoomOptions held_out;
  held_out.split = ItemSplit::kHeldOut;
  RoomOptions training;
  training.split = ItemSplit::kTraining;
  for (uint64_t seed = 50; seed < 54; ++seed) {
    for (const RoomPiece& p : Generate(seed, held_out).interactables) {
      EXPECT_TRUE(p.held_out) << p.short_id;
      EXPECT_TRUE(Library().items[p.item_index].held_out);
    }
    for (const RoomPiece& p : Generate(seed, training).interactables) {
      EXPECT_FALSE(p.held_out) << p.short_id;
    }
  }
}

TEST(GenerateRoomTest, ClutterHasNoGoalsAndIsFloorSized) {
  std::set<std::string> seen;
  for (uint64_t seed = 60; seed < 66; ++seed) {
    const Room room = Generate(seed, AnySplit());
    for (const RoomPiece& p : room.clutter) {
      seen.insert(p.short_id);
      EXPECT_TRUE(p.goals.empty());
      EXPECT_NE(p.short_id, "cup");
      EXPECT_TRUE(Library().items[p.item_index].goals.empty()) << p.short_id;
      // A seat without goals is built as an obstacle: nothing can be done with it.
      EXPECT_FALSE(scene::IsInteractable(p.category)) << p.short_id;
      EXPECT_FALSE(room.scene->FindObject(p.id)->grid.has_value());
    }
  }
  EXPECT_GE(seen.size(), 2u);
}

TEST(GenerateRoomTest, RequiredItemsAndCategories) {
  RoomOptions options = AnySplit();
  options.required_items = {"bed", "chair_a"};
  options.min_interactables = 1;
  options.max_interactables = 3;
  for (uint64_t seed = 70; seed < 73; ++seed) {
    bool has_bed = false, has_chair = false;
    for (const RoomPiece& p : Generate(seed, options).interactables) {
      has_bed |= p.short_id == "bed";
      has_chair |= p.short_id == "chair_a";
    }
    EXPECT_TRUE(has_bed) << seed;
    EXPECT_TRUE(has_chair) << seed;
  }
  RoomOptions chairs = AnySplit();
  chairs.interactable_categories = {ObjectCategory::kChair};
  for (uint64_t seed = 70; seed < 73; ++seed) {
    for (const RoomPiece& p : Generate(seed, chairs).interactables) {
      EXPECT_EQ(p.category, ObjectCategory::kChair);
    }
  }
}

TEST(GenerateRoomTest, FreePointsAreReachableFloor) {
  RoomOptions options = AnySplit();
  options.free_points = 12;
  const Room room = Generate(80, options);
  EXPECT_EQ(room.free_points.size(), 12u);
  EXPECT_EQ(room.free_points.front(), room.start);
  for (const Vec2& p : room.free_points) {
    absl::StatusOr<nav::Path> path =
        room.navmesh->FindPath(Vec3(room.start.x(), 0, room.start.y()), Vec3(p.x(), 0, p.y()));
    ASSERT_TRUE(path.ok());
    EXPECT_FALSE(path->partial);
    EXPECT_LT(path->goal_distance, 0.01f);
    // Clear of all furniture by the agent's radius (less a navmesh cell).
    EXPECT_GT(room.scene->SurfaceDistance(Vec3(p.x(), 0.3f, p.y())), options.agent.radius - 0.1f);
  }
}

TEST(GenerateRoomTest, Errors) {
  RoomOptions bad;
  bad.min_width = 5.0f;
  bad.max_width = 4.0f;
  absl::StatusOr<Room> room = GenerateRoom(Library(), 1, bad);
  ASSERT_FALSE(room.ok());
  EXPECT_EQ(room.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(room.status().message(), HasSubstr("room_options.max_width"));

  RoomOptions missing;
  missing.required_items = {"throne"};
  room = GenerateRoom(Library(), 1, missing);
  ASSERT_FALSE(room.ok());
  EXPECT_EQ(room.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(room.status().message(), HasSubstr("throne"));

  // chair_b is held out: a training room cannot require it.
  RoomOptions wrong_split;
  wrong_split.required_items = {"chair_b"};
  room = GenerateRoom(Library(), 1, wrong_split);
  ASSERT_FALSE(room.ok());
  EXPECT_EQ(room.status().code(), absl::StatusCode::kNotFound);

  FurnitureLibrary no_test_items = TestLibrary();
  for (FurnitureItem& item : no_test_items.items) item.held_out = false;
  RoomOptions held_out;
  held_out.split = ItemSplit::kHeldOut;
  room = GenerateRoom(no_test_items, 1, held_out);
  ASSERT_FALSE(room.ok());
  EXPECT_EQ(room.status().code(), absl::StatusCode::kNotFound);

  // A room too small for any seat and its approach.
  RoomOptions tiny = AnySplit();
  tiny.min_width = tiny.max_width = 2.0f;
  tiny.min_depth = tiny.max_depth = 2.0f;
  tiny.interactable_categories = {ObjectCategory::kBed};
  tiny.max_layout_tries = 2;
  tiny.max_pose_tries = 20;
  room = GenerateRoom(Library(), 1, tiny);
  ASSERT_FALSE(room.ok());
  EXPECT_EQ(room.status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(ToInteractionTargetTest, SitCopiesTheGoalAndLieTakesTheNearestEdge) {
  RoomPiece piece;
  piece.id = "p0_bed";
  piece.pose = geometry::YawTranslation(0.5f, Vec3(1, 0, 2));
  RoomGoal sit;
  sit.action = GoalAction::kSit;
  sit.position = Vec3(1, 0.55f, 2);
  sit.forward = Vec3::UnitX();
  sit.surface_height = 0.45f;
  absl::StatusOr<InteractionTarget> t = ToInteractionTarget(piece, sit, Vec2(0, 0));
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->object_id, "p0_bed");
  EXPECT_TRUE(t->object_transform.isApprox(piece.pose));
  EXPECT_EQ(t->goal_position, sit.position);
  EXPECT_EQ(t->goal_forward, sit.forward);
  EXPECT_EQ(t->surface_height, 0.45f);

  RoomGoal lie = sit;
  lie.action = GoalAction::kLie;
  EXPECT_EQ(ToInteractionTarget(piece, lie, Vec2(0, 0)).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EdgeSeat left, right;
  left.position = Vec3(0.5f, 0.62f, 2);
  left.forward = -Vec3::UnitX();
  left.stand_point = Vec2(0.2f, 2);
  right.position = Vec3(1.5f, 0.62f, 2);
  right.forward = Vec3::UnitX();
  right.stand_point = Vec2(1.8f, 2);
  lie.edges = {left, right};
  t = ToInteractionTarget(piece, lie, Vec2(3, 2));
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->edge_position, right.position);
  EXPECT_EQ(t->edge_forward, right.forward);
  t = ToInteractionTarget(piece, lie, Vec2(-3, 1));
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->edge_position, left.position);
}

// Rooms of the real CC0 library (Debian's sweethome3d-furniture): its
// seats and beds, at catalog size, with their detected goals.
class CatalogRoomsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const testing::Cc0Library* cc0 = testing::LoadCc0Library();
    if (cc0 == nullptr) GTEST_SKIP() << furniture::kDefaultCc0Library << " is not installed";
    library_ = &cc0->library;
  }
  const FurnitureLibrary* library_ = nullptr;
};

TEST_F(CatalogRoomsTest, TrainingAndTestRoomsUseTheirSplitWithReachableGoals) {
  for (ItemSplit split : {ItemSplit::kTraining, ItemSplit::kHeldOut}) {
    RoomOptions options;
    options.split = split;
    const uint64_t seed = split == ItemSplit::kTraining ? 5 : 6;
    absl::StatusOr<Room> room = GenerateRoom(*library_, seed, options);
    ASSERT_TRUE(room.ok()) << room.status();
    ASSERT_FALSE(room->interactables.empty());
    for (const RoomPiece& piece : room->interactables) {
      const FurnitureItem& item = library_->items[piece.item_index];
      EXPECT_EQ(item.held_out, split == ItemSplit::kHeldOut) << item.short_id;
      for (const RoomGoal& goal : piece.goals) {
        const Vec2 stand =
            goal.action == GoalAction::kSit ? goal.stand_point : goal.edges.front().stand_point;
        absl::StatusOr<nav::Path> path = room->navmesh->FindPath(
            Vec3(room->start.x(), 0, room->start.y()), Vec3(stand.x(), 0, stand.y()));
        ASSERT_TRUE(path.ok());
        EXPECT_FALSE(path->partial) << item.short_id;
        EXPECT_LE(path->goal_distance, options.max_approach_gap + 1e-4f) << item.short_id;
      }
    }
    for (const RoomPiece& piece : room->clutter) {
      EXPECT_TRUE(library_->items[piece.item_index].goals.empty()) << piece.short_id;
    }
    // The same seed gives the same room.
    absl::StatusOr<Room> again = GenerateRoom(*library_, seed, options);
    ASSERT_TRUE(again.ok());
    ASSERT_EQ(again->inputs.size(), room->inputs.size());
    for (size_t i = 0; i < room->inputs.size(); ++i) {
      EXPECT_EQ(again->inputs[i].id, room->inputs[i].id);
      EXPECT_TRUE(again->inputs[i].pose.matrix() == room->inputs[i].pose.matrix());
    }
  }
}

}  // namespace
}  // namespace samp::studio
