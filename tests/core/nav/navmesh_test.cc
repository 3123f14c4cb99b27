#include "core/nav/navmesh.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/nav/nav_test_support.h"

namespace samp::nav {
namespace {

using ::samp::nav::testing::GridAStar;
using ::samp::nav::testing::PathClearance;
using ::samp::nav::testing::PointRectDistance;
using ::samp::nav::testing::Rect;
using ::samp::nav::testing::RoomBuilder;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Waypoints lie on the floor (top at y = 0) within this.
constexpr float kFloorTolerance = 0.03f;
// Paths keep the agent radius from obstacles, less this.
constexpr float kClearanceTolerance = 0.01f;
// Navmesh paths are at most this much longer than the grid A* reference.
constexpr float kMaxLengthRatio = 1.03f;

// What the geometric checks measured, per agent radius, printed at the end.
struct Measured {
  float min_clearance_minus_radius = std::numeric_limits<float>::infinity();
  float max_ratio_astar = 0.0f;
  float max_ratio_smoothed = 0.0f;
  float sum_ratio_astar = 0.0f;
  float sum_ratio_smoothed = 0.0f;
  int compared = 0;
  int checked = 0;
};
std::map<float, Measured>& Stats() {
  static auto* stats = new std::map<float, Measured>;
  return *stats;
}
class PrintStats : public ::testing::Environment {
 public:
  void TearDown() override {
    for (const auto& [radius, s] : Stats()) {
      std::printf(
          "[ nav stats ] radius %.2f: %d paths, min (clearance - radius) %+.2e m; %d vs grid A*: "
          "length / A* max %.4f mean %.4f; length / shortcut A* max %.4f mean %.4f\n",
          radius, s.checked, s.min_clearance_minus_radius, s.compared, s.max_ratio_astar,
          s.compared ? s.sum_ratio_astar / s.compared : 0.0f, s.max_ratio_smoothed,
          s.compared ? s.sum_ratio_smoothed / s.compared : 0.0f);
    }
  }
};
const auto* const kPrintStats = ::testing::AddGlobalTestEnvironment(new PrintStats);

std::string Msg(const absl::Status& status) { return std::string(status.message()); }

float Horizontal(const Vec3& a, const Vec3& b) { return std::hypot(a.x() - b.x(), a.z() - b.z()); }

// The invariants every path must satisfy: on the floor, clear of every
// obstacle by the radius, consistent length, and (when complete) not longer
// than an independent grid A* by more than kMaxLengthRatio.
void ExpectSoundPath(const Path& path, const RoomBuilder& room, float radius) {
  ASSERT_GE(path.waypoints.size(), 2u);
  float length = 0.0f;
  for (size_t i = 0; i < path.waypoints.size(); ++i) {
    EXPECT_NEAR(path.waypoints[i].y(), 0.0f, kFloorTolerance) << "waypoint " << i;
    if (i > 0) {
      length += (path.waypoints[i] - path.waypoints[i - 1]).norm();
      if (path.waypoints.size() > 2) {
        EXPECT_GT((path.waypoints[i] - path.waypoints[i - 1]).norm(), 1e-4f)
            << "repeated waypoint " << i;
      }
    }
  }
  EXPECT_NEAR(path.length, length, 1e-4f);
  const float clearance = PathClearance(path.waypoints, room.footprints(), room.floor());
  EXPECT_GE(clearance, radius - kClearanceTolerance);
  Measured& stats = Stats()[radius];
  stats.min_clearance_minus_radius = std::min(stats.min_clearance_minus_radius, clearance - radius);
  ++stats.checked;
  if (path.partial) return;
  const auto grid = GridAStar(path.waypoints.front(), path.waypoints.back(), room.footprints(),
                              room.floor(), radius);
  ASSERT_TRUE(grid.has_value()) << "grid A* finds no path but the navmesh does";
  EXPECT_LE(path.length, kMaxLengthRatio * grid->length)
      << "grid A* " << grid->length << ", shortcut " << grid->smoothed_length << "; waypoints "
      << ::testing::PrintToString(path.waypoints);
  if (grid->length > 0.05f) {
    const float ratio = path.length / grid->length;
    const float ratio_smoothed = path.length / grid->smoothed_length;
    stats.max_ratio_astar = std::max(stats.max_ratio_astar, ratio);
    stats.max_ratio_smoothed = std::max(stats.max_ratio_smoothed, ratio_smoothed);
    stats.sum_ratio_astar += ratio;
    stats.sum_ratio_smoothed += ratio_smoothed;
    ++stats.compared;
  }
}

// 8 x 6 m room, walls, a 1 m box in the middle.
RoomBuilder BoxRoom() {
  RoomBuilder room(0, 0, 8, 6);
  room.Walls().Box(3.5f, 2.5f, 4.5f, 3.5f, 0.8f);
  return room;
}

// 8 x 6 m room with a table, a box, a pillar, a sofa and a cabinet. Every gap
// is either wide open (>= 1.2 m) or closed (<= 0.3 m), so that the navmesh
// and the grid reference agree on connectivity for radii up to 0.4 m.
RoomBuilder FurnishedRoom() {
  RoomBuilder room(0, 0, 8, 6);
  room.Walls()
      .Box(1.5f, 1.5f, 2.7f, 2.3f, 0.75f)  // table
      .Box(4.0f, 2.6f, 4.8f, 3.4f, 1.0f)   // box
      .Box(2.0f, 4.2f, 2.4f, 4.6f, 2.5f)   // pillar
      .Box(5.0f, 4.7f, 7.9f, 5.9f, 0.45f)  // sofa against two walls
      .Box(6.3f, 0.1f, 7.9f, 0.7f, 1.5f);  // cabinet
  return room;
}

// 10 x 8 m room with boxes turned by 45, 30, 10 and -20 degrees, so that
// obstacle edges cross the voxel grid at every angle. Gaps are >= 1.3 m.
RoomBuilder TurnedFurnitureRoom() {
  constexpr float kDeg = 3.14159265f / 180.0f;
  RoomBuilder room(0, 0, 10, 8);
  room.Walls()
      .RotatedBox(3.2f, 2.6f, 0.6f, 0.4f, 45 * kDeg, 0.8f)
      .RotatedBox(7.0f, 2.5f, 0.8f, 0.3f, 30 * kDeg, 0.45f)
      .RotatedBox(5.0f, 5.8f, 0.5f, 0.5f, 10 * kDeg, 1.0f)
      .RotatedBox(2.2f, 5.6f, 0.3f, 0.9f, -20 * kDeg, 0.75f);
  return room;
}

// 6 x 6 m room whose free floor is an L of 1.5 m wide corridors: a strip
// along z = 0.1 .. 1.6 and a strip along x = 4.4 .. 5.9, around a solid block.
constexpr float kLInnerX = 4.4f;
constexpr float kLInnerZ = 1.6f;
const Vec3 kLStart(0.8f, 0, 0.85f);
const Vec3 kLGoal(5.15f, 0, 5.2f);
RoomBuilder LCorridor() {
  RoomBuilder room(0, 0, 6, 6);
  room.Walls().Box(0.1f, kLInnerZ, kLInnerX, 5.9f, 2.5f);
  return room;
}

// 6 x 6 m room split by two interior walls into an S: along the bottom,
// up through a gap on the right, back along the middle, up through a gap on
// the left and along the top. No polygon spans two legs, so a path takes at
// least five polygons.
const Vec3 kSStart(0.8f, 0, 1.0f);
const Vec3 kSGoal(4.5f, 0, 5.2f);
RoomBuilder SCorridor() {
  RoomBuilder room(0, 0, 6, 6);
  room.Walls().Box(0.1f, 2.0f, 4.6f, 2.1f, 2.5f).Box(1.4f, 4.0f, 5.9f, 4.1f, 2.5f);
  return room;
}

std::unique_ptr<const NavMesh> BuildOrDie(const RoomBuilder& room, const AgentParams& agent) {
  auto mesh = NavMesh::Build(room.Input(), agent);
  EXPECT_TRUE(mesh.ok()) << mesh.status();
  return mesh.ok() ? std::move(mesh).value() : nullptr;
}

AgentParams Agent(float radius) {
  AgentParams agent;
  agent.radius = radius;
  return agent;
}

// ---------------------------------------------------------------------------

TEST(ValidateAgentTest, AcceptsDefaults) { EXPECT_TRUE(ValidateAgent(AgentParams{}).ok()); }

TEST(ValidateAgentTest, RejectsEachFieldOutsideItsLimitsNamingIt) {
  AgentParams agent;
  agent.radius = 2.0f;
  EXPECT_EQ(Msg(ValidateAgent(agent)), "agent.radius: must be in [0.05, 1], got 2");
  agent = {};
  agent.radius = kNaN;
  EXPECT_THAT(Msg(ValidateAgent(agent)), StartsWith("agent.radius: "));
  agent = {};
  agent.height = 0.3f;
  EXPECT_THAT(Msg(ValidateAgent(agent)), StartsWith("agent.height: must be in [0.5, 2.5]"));
  agent = {};
  agent.max_climb = -0.1f;
  EXPECT_THAT(Msg(ValidateAgent(agent)), StartsWith("agent.max_climb: "));
  agent = {};
  agent.max_slope_deg = 90.0f;
  EXPECT_THAT(Msg(ValidateAgent(agent)), StartsWith("agent.max_slope_deg: "));
  agent = {};
  agent.height = 0.5f;
  agent.max_climb = 0.5f;
  EXPECT_THAT(Msg(ValidateAgent(agent)), StartsWith("agent.max_climb: must be < agent.height"));
  EXPECT_EQ(ValidateAgent(agent).code(), absl::StatusCode::kInvalidArgument);
}

TEST(NavMeshBuildTest, BuildsOneMeshForTheBoxRoom) {
  auto mesh = NavMesh::Build(BoxRoom().Input(), Agent(0.25f));
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_GT((*mesh)->polygon_count(), 0);
  EXPECT_GT((*mesh)->MemoryBytes(), 1000u);
  EXPECT_EQ((*mesh)->agent().radius, 0.25f);
}

TEST(NavMeshBuildTest, RejectsBadAgentAndOptionsNamingTheField) {
  const NavInput input = BoxRoom().Input();
  auto bad_agent = NavMesh::Build(input, Agent(0.01f));
  EXPECT_EQ(bad_agent.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(bad_agent.status()), StartsWith("agent.radius"));
  NavBuildOptions options;
  options.cell_size = 2.0f;
  auto bad_cell = NavMesh::Build(input, AgentParams{}, options);
  EXPECT_EQ(bad_cell.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(bad_cell.status()), StartsWith("options.cell_size"));
}

TEST(NavMeshBuildTest, RejectsInputWithoutWalkableTriangles) {
  NavInput input = BoxRoom().Input();
  input.walkable = {};
  auto mesh = NavMesh::Build(input, AgentParams{});
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(mesh.status()), StartsWith("input.walkable"));
}

TEST(NavMeshBuildTest, RejectsNonFiniteAndOutOfRangeInputNamingTheElement) {
  NavInput input = BoxRoom().Input();
  input.obstacles.vertices[3].x() = kNaN;
  auto nan = NavMesh::Build(input, AgentParams{});
  EXPECT_EQ(nan.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(nan.status()), StartsWith("input.obstacles.vertices[3]"));
  input = BoxRoom().Input();
  input.walkable.triangles[1][2] = 999;
  auto index = NavMesh::Build(input, AgentParams{});
  EXPECT_THAT(Msg(index.status()), StartsWith("input.walkable.triangles[1]"));
}

TEST(NavMeshBuildTest, RefusesHeightfieldOverTheCellLimit) {
  NavBuildOptions options;
  options.max_heightfield_cells = 1000;  // the room needs 96 x 72
  auto mesh = NavMesh::Build(BoxRoom().Input(), Agent(0.25f), options);
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(Msg(mesh.status()), HasSubstr("max_heightfield_cells"));
}

TEST(NavMeshBuildTest, RejectsFloorTooSmallForTheAgent) {
  RoomBuilder closet(0, 0, 0.6f, 0.6f);
  closet.Walls();
  auto mesh = NavMesh::Build(closet.Input(), Agent(0.25f));
  EXPECT_EQ(mesh.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(mesh.status()), StartsWith("input.walkable: no navigable floor"));
}

TEST(NavMeshBuildTest, WalkableBoxTopIsNavigableButObstacleBoxTopIsNot) {
  // As an obstacle a low platform is solid: a start on it snaps to the floor.
  RoomBuilder room(0, 0, 6, 6);
  room.Walls().Box(2, 2, 4, 4, 0.45f);
  auto as_obstacle = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(as_obstacle, nullptr);
  auto on_obstacle = as_obstacle->FindPath(Vec3(3, 0.45f, 3), Vec3(1, 0, 1));
  ASSERT_TRUE(on_obstacle.ok()) << on_obstacle.status();
  EXPECT_NEAR(on_obstacle->waypoints.front().y(), 0.0f, kFloorTolerance);

  // Offered as walkable (a scene without floor objects), its top is floor.
  NavInput input = room.Input();
  testing::AddBox(Vec3(2, 0, 2), Vec3(4, 0.45f, 4), &input.walkable);
  input.obstacles = {};
  RoomBuilder walls_only(0, 0, 6, 6);
  walls_only.Walls();
  input.obstacles = walls_only.Input().obstacles;
  auto as_walkable = NavMesh::Build(input, Agent(0.25f));
  ASSERT_TRUE(as_walkable.ok()) << as_walkable.status();
  auto on_walkable = (*as_walkable)->FindPath(Vec3(3, 0.45f, 3), Vec3(3.2f, 0.45f, 3.1f));
  ASSERT_TRUE(on_walkable.ok()) << on_walkable.status();
  EXPECT_NEAR(on_walkable->waypoints.front().y(), 0.45f, kFloorTolerance);
  EXPECT_NEAR(Horizontal(on_walkable->waypoints.front(), Vec3(3, 0, 3)), 0.0f, 1e-3f);
}

// ---------------------------------------------------------------------------

TEST(FindPathTest, GoesAroundTheBoxInTheMiddleOfTheRoom) {
  const RoomBuilder room = BoxRoom();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  const Vec3 start(1, 0, 3);
  const Vec3 goal(7, 0, 3.1f);
  auto path = mesh->FindPath(start, goal);
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_FALSE(path->partial);
  EXPECT_GE(path->waypoints.size(), 3u) << "a straight line would cross the box";
  EXPECT_LT(Horizontal(path->waypoints.front(), start), 1e-3f);
  EXPECT_LT(Horizontal(path->waypoints.back(), goal), 1e-3f);
  EXPECT_LT(path->goal_distance, 1e-3f);
  ExpectSoundPath(*path, room, 0.25f);
}

TEST(FindPathTest, StraightLineWhenNothingIsInTheWay) {
  const RoomBuilder room = BoxRoom();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  auto path = mesh->FindPath(Vec3(1, 0, 1), Vec3(7, 0, 1.2f));
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_EQ(path->waypoints.size(), 2u);
  EXPECT_NEAR(path->length, std::hypot(6.0f, 0.2f), 0.03f);
  ExpectSoundPath(*path, room, 0.25f);
}

TEST(FindPathTest, TurnsTheCornerOfAnLShapedCorridor) {
  const RoomBuilder room = LCorridor();
  for (float radius : {0.15f, 0.25f, 0.4f}) {
    SCOPED_TRACE(radius);
    auto mesh = BuildOrDie(room, Agent(radius));
    ASSERT_NE(mesh, nullptr);
    auto path = mesh->FindPath(kLStart, kLGoal);
    ASSERT_TRUE(path.ok()) << path.status();
    EXPECT_FALSE(path->partial);
    ASSERT_GE(path->waypoints.size(), 3u);
    // Every corner hugs the inner corner of the L.
    for (size_t i = 1; i + 1 < path->waypoints.size(); ++i) {
      EXPECT_LT(Horizontal(path->waypoints[i], Vec3(kLInnerX, 0, kLInnerZ)), radius + 0.25f) << i;
    }
    ExpectSoundPath(*path, room, radius);
  }
}

// Checks ExpectSoundPath on random start/goal pairs well inside the free
// space of `room` (so that they lie on the mesh and the room is connected).
void ExpectRandomQueriesSound(const RoomBuilder& room, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(room.floor().min_x, room.floor().max_x);
  std::uniform_real_distribution<float> z(room.floor().min_z, room.floor().max_z);
  for (float radius : {0.15f, 0.25f, 0.4f}) {
    SCOPED_TRACE(radius);
    auto mesh = BuildOrDie(room, Agent(radius));
    ASSERT_NE(mesh, nullptr);
    const auto sample = [&] {
      for (;;) {
        const Vec3 p(x(rng), 0, z(rng));
        bool clear = true;
        for (const auto& f : room.footprints()) {
          clear = clear && testing::PointFootprintDistance(p, f) > radius + 0.35f;
        }
        if (clear) return p;
      }
    };
    for (int i = 0; i < 25; ++i) {
      const Vec3 start = sample();
      const Vec3 goal = sample();
      SCOPED_TRACE(::testing::Message() << "query " << i << " (" << start.transpose() << ") -> ("
                                        << goal.transpose() << ")");
      auto path = mesh->FindPath(start, goal);
      ASSERT_TRUE(path.ok()) << path.status();
      EXPECT_FALSE(path->partial);
      EXPECT_LT(Horizontal(path->waypoints.front(), start), 1e-3f);
      EXPECT_LT(path->goal_distance, 1e-3f);
      ExpectSoundPath(*path, room, radius);
    }
  }
}

TEST(FindPathTest, RandomQueriesInAFurnishedRoomAreSound) {
  ExpectRandomQueriesSound(FurnishedRoom(), 20240611);
}

TEST(FindPathTest, RandomQueriesAmongTurnedFurnitureAreSound) {
  ExpectRandomQueriesSound(TurnedFurnitureRoom(), 424242);
}

TEST(FindPathTest, EnclosedGoalGivesPartialPathEndingAtTheFence) {
  RoomBuilder room(0, 0, 6, 6);
  // A closed fence, 1.5 x 3 m outside, 1.2 m high, around the goal.
  const Rect fence{2.25f, 1.5f, 3.75f, 4.5f};
  room.Walls()
      .Box(fence.min_x, fence.min_z, fence.max_x, fence.min_z + 0.1f, 1.2f)
      .Box(fence.min_x, fence.max_z - 0.1f, fence.max_x, fence.max_z, 1.2f)
      .Box(fence.min_x, fence.min_z, fence.min_x + 0.1f, fence.max_z, 1.2f)
      .Box(fence.max_x - 0.1f, fence.min_z, fence.max_x, fence.max_z, 1.2f);
  const float radius = 0.25f;
  auto mesh = BuildOrDie(room, Agent(radius));
  ASSERT_NE(mesh, nullptr);
  // Nearer the fence's -x side than any other, on the floor inside it.
  const Vec3 goal(2.8f, 0, 3);
  auto path = mesh->FindPath(Vec3(1, 0, 1), goal);
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_TRUE(path->partial);
  const Vec3& end = path->waypoints.back();
  const float to_fence = PointRectDistance(end, fence);
  EXPECT_GE(to_fence, radius - kClearanceTolerance);
  EXPECT_LE(to_fence, radius + 0.2f);
  EXPECT_LT(end.x(), fence.min_x) << "ends at the side nearest the goal";
  EXPECT_NEAR(end.z(), goal.z(), 0.2f);
  EXPECT_NEAR(path->goal_distance, Horizontal(end, goal), 1e-4f);
  EXPECT_GE(path->goal_distance, goal.x() - fence.min_x + radius - kClearanceTolerance);
  ExpectSoundPath(*path, room, radius);
}

TEST(FindPathTest, GoalOnOrInsideASeatIsReachedBesideIt) {
  RoomBuilder room(0, 0, 6, 6);
  const Rect seat{2.7f, 2.7f, 3.3f, 3.3f};
  room.Walls().Box(seat.min_x, seat.min_z, seat.max_x, seat.max_z, 0.45f);
  const float radius = 0.25f;
  auto mesh = BuildOrDie(room, Agent(radius));
  ASSERT_NE(mesh, nullptr);
  for (const Vec3& goal : {Vec3(3, 0.45f, 3), Vec3(3, 0.2f, 3), Vec3(3.25f, 0.45f, 3.0f)}) {
    SCOPED_TRACE(::testing::Message() << "goal " << goal.transpose());
    auto path = mesh->FindPath(Vec3(1, 0, 1), goal);
    ASSERT_TRUE(path.ok()) << path.status();
    EXPECT_FALSE(path->partial);
    const Vec3& end = path->waypoints.back();
    EXPECT_GE(PointRectDistance(end, seat), radius - kClearanceTolerance);
    EXPECT_LE(PointRectDistance(end, seat), radius + 0.2f);
    EXPECT_LE(path->goal_distance, PointRectDistance(goal, seat) + 0.3f + radius + 0.2f);
    if (goal.x() > 3.2f) {
      EXPECT_GT(end.x(), seat.max_x) << "reached on the side nearest the goal";
    }
    ExpectSoundPath(*path, room, radius);
  }
}

TEST(FindPathTest, GoalOnABedIsReachedBesideItsNearestSide) {
  RoomBuilder room(0, 0, 6, 6);
  const Rect bed{2.0f, 2.0f, 4.0f, 3.6f};
  room.Walls().Box(bed.min_x, bed.min_z, bed.max_x, bed.max_z, 0.6f);
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  const Vec3 goal(3.0f, 0.6f, 3.3f);  // 0.3 m from the +z side
  auto path = mesh->FindPath(Vec3(1, 0, 1), goal);
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_FALSE(path->partial);
  EXPECT_GT(path->waypoints.back().z(), bed.max_z);
  EXPECT_LE(path->goal_distance, 0.3f + 0.25f + 0.2f);
  ExpectSoundPath(*path, room, 0.25f);
}

TEST(FindPathTest, GoalOnFurnitureIgnoresAnUnreachablePocketBesideIt) {
  // A bed whose far side leaves a strip of floor against the wall, closed at
  // both ends by bedside tables: the strip is nearer to the goal than the open
  // side, but the walk must end on the side the start can reach.
  RoomBuilder room(0, 0, 6, 6);
  const Rect bed{2.0f, 1.1f, 4.0f, 3.0f};
  room.Walls()
      .Box(bed.min_x, bed.min_z, bed.max_x, bed.max_z, 0.6f)
      .Box(1.4f, 0.0f, 2.0f, 1.1f, 0.5f)
      .Box(4.0f, 0.0f, 4.6f, 1.1f, 0.5f);
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  const Vec3 goal(3.0f, 0.6f, 1.5f);  // 0.4 m from the strip side, 1 m from the ends
  auto path = mesh->FindPath(Vec3(1, 0, 5), goal);
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_FALSE(path->partial);
  EXPECT_GT(path->waypoints.back().z(), bed.min_z);  // not in the strip behind the bed
  EXPECT_LE(path->goal_distance, 1.0f + 0.25f + 0.2f);
  ExpectSoundPath(*path, room, 0.25f);

  // A goal standing on the strip's own floor is unreachable: partial.
  auto into_pocket = mesh->FindPath(Vec3(1, 0, 5), Vec3(3.0f, 0.0f, 0.55f));
  ASSERT_TRUE(into_pocket.ok()) << into_pocket.status();
  EXPECT_TRUE(into_pocket->partial);
}

TEST(FindPathTest, RejectsStartOutsideTheSceneOrNotFiniteNamingStart) {
  auto mesh = BuildOrDie(BoxRoom(), Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  for (const Vec3& start : {Vec3(-5, 0, 3), Vec3(1, 10, 3), Vec3(kNaN, 0, 3)}) {
    auto path = mesh->FindPath(start, Vec3(7, 0, 3));
    EXPECT_EQ(path.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(Msg(path.status()), StartsWith("start: "));
  }
}

TEST(FindPathTest, RejectsGoalOutsideTheSceneOrNotFiniteNamingGoal) {
  auto mesh = BuildOrDie(BoxRoom(), Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  for (const Vec3& goal : {Vec3(100, 0, 0), Vec3(1, 0, kNaN)}) {
    auto path = mesh->FindPath(Vec3(1, 0, 3), goal);
    EXPECT_EQ(path.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(Msg(path.status()), StartsWith("goal: "));
  }
}

TEST(FindPathTest, StartFarFromAnyFloorIsAnErrorButSuchAGoalIsPartial) {
  RoomBuilder room(0, 0, 10, 10);
  const Rect block{1.5f, 1.5f, 8.5f, 8.5f};
  room.Walls().Box(block.min_x, block.min_z, block.max_x, block.max_z, 1.0f);
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  const Vec3 centre(5, 1.0f, 5);
  auto from_centre = mesh->FindPath(centre, Vec3(0.7f, 0, 0.7f));
  EXPECT_EQ(from_centre.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(from_centre.status()), StartsWith("start: no navigable floor within 2 m"));

  auto to_centre = mesh->FindPath(Vec3(0.7f, 0, 0.7f), centre);
  ASSERT_TRUE(to_centre.ok()) << to_centre.status();
  EXPECT_TRUE(to_centre->partial);
  EXPECT_LE(PointRectDistance(to_centre->waypoints.back(), block), 0.25f + 0.2f);
  ExpectSoundPath(*to_centre, room, 0.25f);
}

TEST(FindPathTest, WindsThroughAnSShapedCorridor) {
  const RoomBuilder room = SCorridor();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  auto path = mesh->FindPath(kSStart, kSGoal);
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_FALSE(path->partial);
  EXPECT_GE(path->waypoints.size(), 6u) << "four turns";
  EXPECT_LT(path->goal_distance, 1e-3f);
  ExpectSoundPath(*path, room, 0.25f);
}

TEST(FindPathTest, TinyNodeBudgetGivesPartialPathNotAnError) {
  const RoomBuilder room = SCorridor();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  PathLimits limits;
  limits.max_search_nodes = 4;
  auto path = mesh->FindPath(kSStart, kSGoal, limits);
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_TRUE(path->partial);
  EXPECT_LT(Horizontal(path->waypoints.front(), kSStart), 1e-3f);
  EXPECT_GT(path->goal_distance, 1.0f);
  ExpectSoundPath(*path, room, 0.25f);
  // The default budget reaches the goal.
  auto full = mesh->FindPath(kSStart, kSGoal);
  ASSERT_TRUE(full.ok());
  EXPECT_FALSE(full->partial);
}

TEST(FindPathTest, WaypointLimitCutsThePathAndMarksItPartial) {
  const RoomBuilder room = LCorridor();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  PathLimits limits;
  limits.max_waypoints = 2;
  auto path = mesh->FindPath(kLStart, kLGoal, limits);
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_TRUE(path->partial);
  EXPECT_EQ(path->waypoints.size(), 2u);
  ExpectSoundPath(*path, room, 0.25f);
}

TEST(FindPathTest, RejectsLimitsOutOfRangeNamingTheField) {
  auto mesh = BuildOrDie(BoxRoom(), Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  PathLimits limits;
  limits.max_search_nodes = 0;
  EXPECT_THAT(Msg(mesh->FindPath(Vec3(1, 0, 1), Vec3(2, 0, 2), limits).status()),
              StartsWith("limits.max_search_nodes: must be in [4, 65535], got 0"));
  limits = {};
  limits.max_corridor_polys = 0;
  EXPECT_THAT(Msg(mesh->FindPath(Vec3(1, 0, 1), Vec3(2, 0, 2), limits).status()),
              StartsWith("limits.max_corridor_polys"));
  limits = {};
  limits.max_waypoints = 1;
  EXPECT_THAT(Msg(mesh->FindPath(Vec3(1, 0, 1), Vec3(2, 0, 2), limits).status()),
              StartsWith("limits.max_waypoints"));
}

TEST(FindPathTest, GoalAtTheStartGivesTwoEqualWaypoints) {
  auto mesh = BuildOrDie(BoxRoom(), Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  auto path = mesh->FindPath(Vec3(1, 0, 1), Vec3(1, 0, 1));
  ASSERT_TRUE(path.ok()) << path.status();
  ASSERT_EQ(path->waypoints.size(), 2u);
  EXPECT_EQ(path->waypoints[0], path->waypoints[1]);
  EXPECT_EQ(path->length, 0.0f);
  EXPECT_FALSE(path->partial);
}

TEST(FindPathTest, ConcurrentQueriesMatchSerialResults) {
  const RoomBuilder room = FurnishedRoom();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(0.5f, 7.5f);
  std::uniform_real_distribution<float> z(0.5f, 5.5f);
  std::vector<std::pair<Vec3, Vec3>> queries;
  for (int i = 0; i < 64; ++i)
    queries.emplace_back(Vec3(x(rng), 0, z(rng)), Vec3(x(rng), 0, z(rng)));
  std::vector<Path> serial;
  for (const auto& [s, g] : queries) {
    auto path = mesh->FindPath(s, g);
    ASSERT_TRUE(path.ok()) << path.status();
    serial.push_back(*path);
  }
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 20; ++round) {
        for (size_t i = 0; i < queries.size(); ++i) {
          auto path = mesh->FindPath(queries[i].first, queries[i].second);
          if (!path.ok() || path->waypoints != serial[i].waypoints ||
              path->partial != serial[i].partial) {
            ++mismatches[t];
          }
        }
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

}  // namespace

// ---------------------------------------------------------------------------
// NearestNavigable and MoveAlongSurface

TEST(NearestNavigableTest, PointOnTheFloorIsItselfAndPointInABoxIsBesideIt) {
  const RoomBuilder room = BoxRoom();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  auto here = mesh->NearestNavigable(Vec3(1, 0, 3));
  ASSERT_TRUE(here.ok()) << here.status();
  EXPECT_LT(Horizontal(*here, Vec3(1, 0, 3)), 1e-3f);
  // The box spans x 3.5 .. 4.5; from its middle the nearest navigable
  // floor is the agent radius outside one of its faces.
  auto beside = mesh->NearestNavigable(Vec3(4.0f, 0.0f, 3.0f));
  ASSERT_TRUE(beside.ok()) << beside.status();
  EXPECT_NEAR(Horizontal(*beside, Vec3(4.0f, 0.0f, 3.0f)), 0.5f + 0.25f, 0.12f);
  EXPECT_GE(PointRectDistance(*beside, Rect{3.5f, 2.5f, 4.5f, 3.5f}), 0.2f);
}

TEST(NearestNavigableTest, NothingWithinTheDistanceIsNotFoundAndBadInputNamesTheField) {
  const RoomBuilder room = BoxRoom();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  auto none = mesh->NearestNavigable(Vec3(4.0f, 0.0f, 3.0f), 0.2f);
  EXPECT_EQ(none.status().code(), absl::StatusCode::kNotFound) << none.status();
  auto nan = mesh->NearestNavigable(Vec3(std::nanf(""), 0, 1));
  EXPECT_EQ(nan.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(nan.status().message()), ::testing::HasSubstr("point"));
  auto bad = mesh->NearestNavigable(Vec3(1, 0, 1), 0.0f);
  EXPECT_THAT(std::string(bad.status().message()), ::testing::HasSubstr("max_distance"));
}

TEST(MoveAlongSurfaceTest, FreeMoveArrivesAndAMoveIntoAWallSlidesAlongIt) {
  const RoomBuilder room = BoxRoom();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  auto free_move = mesh->MoveAlongSurface(Vec3(1, 0, 1), Vec3(1.2f, 0, 1.1f));
  ASSERT_TRUE(free_move.ok()) << free_move.status();
  EXPECT_LT(Horizontal(*free_move, Vec3(1.2f, 0, 1.1f)), 1e-3f);
  // Walls stand just inside the floor edge (x = 0 .. 0.1): the walk from
  // x = 0.5 to x = -1 stops at the wall's face plus the radius, and its
  // sideways part is kept (a slide, not a stop).
  auto slide = mesh->MoveAlongSurface(Vec3(0.5f, 0, 2), Vec3(-1.0f, 0, 2.5f));
  ASSERT_TRUE(slide.ok()) << slide.status();
  EXPECT_NEAR(slide->x(), 0.1f + 0.25f, 0.1f);
  EXPECT_NEAR(slide->z(), 2.5f, 0.05f);
  // Into the box in the middle: stopped outside it.
  auto blocked = mesh->MoveAlongSurface(Vec3(2.5f, 0, 3), Vec3(4.0f, 0, 3));
  ASSERT_TRUE(blocked.ok()) << blocked.status();
  EXPECT_GE(PointRectDistance(*blocked, Rect{3.5f, 2.5f, 4.5f, 3.5f}), 0.2f);
}

TEST(MoveAlongSurfaceTest, RejectsAStartOutsideTheSceneAndANonFiniteEndNamingThem) {
  const RoomBuilder room = BoxRoom();
  auto mesh = BuildOrDie(room, Agent(0.25f));
  ASSERT_NE(mesh, nullptr);
  auto bad_start = mesh->MoveAlongSurface(Vec3(50, 0, 1), Vec3(1, 0, 1));
  EXPECT_THAT(std::string(bad_start.status().message()), ::testing::HasSubstr("start"));
  auto bad_end = mesh->MoveAlongSurface(Vec3(1, 0, 1), Vec3(1, 0, std::nanf("")));
  EXPECT_EQ(bad_end.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad_end.status().message()), ::testing::HasSubstr("end"));
}

}  // namespace samp::nav
