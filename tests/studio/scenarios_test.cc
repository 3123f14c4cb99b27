// The named recording scenarios: their names, determinism per route seed,
// the shape of each script, and that the room's routes are navmesh paths.
#include "studio/scenarios.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::studio {
namespace {

using ::testing::HasSubstr;

constexpr float kPi = 3.14159265358979f;
constexpr float kDegrees = kPi / 180.0f;
constexpr Scenario kAll[] = {Scenario::kIdle, Scenario::kWalk,  Scenario::kRun,
                             Scenario::kTurn, Scenario::kMixed, Scenario::kRoom};
constexpr Scenario kOpenFloor[] = {Scenario::kIdle, Scenario::kWalk, Scenario::kRun,
                                   Scenario::kTurn, Scenario::kMixed};

bool SameMove(const Move& a, const Move& b) {
  if (a.kind != b.kind || a.duration_s != b.duration_s || a.yaw != b.yaw || a.gait != b.gait ||
      a.speed != b.speed || a.route.size() != b.route.size()) {
    return false;
  }
  for (size_t i = 0; i < a.route.size(); ++i) {
    if (a.route[i] != b.route[i]) return false;
  }
  return true;
}

// Bit-for-bit equality: determinism is exact, not approximate.
bool SameScript(const LocomotionScript& a, const LocomotionScript& b) {
  if (a.start != b.start || a.start_yaw != b.start_yaw || a.floor_height != b.floor_height ||
      a.sequence_id != b.sequence_id || a.moves.size() != b.moves.size()) {
    return false;
  }
  for (size_t i = 0; i < a.moves.size(); ++i) {
    if (!SameMove(a.moves[i], b.moves[i])) return false;
  }
  return true;
}

LocomotionScript Build(Scenario scenario, uint64_t route_seed) {
  absl::StatusOr<LocomotionScript> script = BuildScenario(scenario, route_seed);
  EXPECT_TRUE(script.ok()) << ScenarioName(scenario) << " " << route_seed << ": "
                           << script.status();
  return script.ok() ? *std::move(script) : LocomotionScript{};
}

// Angle from `from` to `to` in (-pi, pi].
float TurnBetween(const Vec2& from, const Vec2& to) {
  return std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to));
}

float Wrap(float angle) { return std::remainder(angle, 2.0f * kPi); }

Vec2 Heading(float yaw) { return Vec2(std::sin(yaw), std::cos(yaw)); }

TEST(ParseScenarioTest, NamesRoundTrip) {
  for (Scenario s : kAll) {
    absl::StatusOr<Scenario> parsed = ParseScenario(ScenarioName(s));
    ASSERT_TRUE(parsed.ok()) << parsed.status();
    EXPECT_EQ(*parsed, s);
  }
  EXPECT_EQ(ScenarioName(Scenario::kMixed), "mixed");
  EXPECT_EQ(ScenarioName(Scenario::kRoom), "room");
}

TEST(ParseScenarioTest, UnknownNameListsTheValidOnes) {
  absl::StatusOr<Scenario> parsed = ParseScenario("jog");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(parsed.status().message(), HasSubstr("'jog'"));
  EXPECT_THAT(parsed.status().message(), HasSubstr("idle, walk, run, turn, mixed, room"));
  EXPECT_FALSE(ParseScenario("Walk").ok());
  EXPECT_FALSE(ParseScenario("").ok());
}

class OpenFloorScenarioTest : public ::testing::TestWithParam<Scenario> {};

TEST_P(OpenFloorScenarioTest, IsDeterministicPerRouteSeed) {
  for (uint64_t seed : {0ull, 1ull, 17ull, 0xffffffffffffffffull}) {
    EXPECT_TRUE(SameScript(Build(GetParam(), seed), Build(GetParam(), seed))) << seed;
  }
}

TEST_P(OpenFloorScenarioTest, DiffersAcrossRouteSeeds) {
  const LocomotionScript first = Build(GetParam(), 1);
  for (uint64_t seed = 2; seed <= 6; ++seed) {
    LocomotionScript other = Build(GetParam(), seed);
    other.sequence_id = first.sequence_id;  // differs by construction
    EXPECT_FALSE(SameScript(first, other)) << seed;
  }
}

TEST_P(OpenFloorScenarioTest, PassesValidateScriptAndNamesItsSequence) {
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const LocomotionScript script = Build(GetParam(), seed);
    ASSERT_TRUE(ValidateScript(script).ok()) << seed << ": " << ValidateScript(script);
    EXPECT_EQ(script.sequence_id,
              std::string(ScenarioName(GetParam())) + "-route-" + std::to_string(seed));
    EXPECT_EQ(script.floor_height, 0.0f);
    EXPECT_EQ(script.start, Vec2::Zero());
    for (const Move& move : script.moves) {
      EXPECT_EQ(move.speed, 0.0f) << "the style chooses the speed";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllOnOpenFloor, OpenFloorScenarioTest, ::testing::ValuesIn(kOpenFloor),
                         [](const ::testing::TestParamInfo<Scenario>& info) {
                           return std::string(ScenarioName(info.param));
                         });

TEST(IdleScenarioTest, StandsEightSeconds) {
  const LocomotionScript script = Build(Scenario::kIdle, 5);
  ASSERT_EQ(script.moves.size(), 1u);
  EXPECT_EQ(script.moves[0].kind, Move::Kind::kIdle);
  EXPECT_FLOAT_EQ(script.moves[0].duration_s, 8.0f);
}

// Idle, one kFollow of `gait` whose legs and turns are within the bounds,
// idle.
void ExpectRouteShape(const LocomotionScript& script, Gait gait, float min_leg, float max_leg) {
  ASSERT_EQ(script.moves.size(), 3u);
  EXPECT_EQ(script.moves[0].kind, Move::Kind::kIdle);
  EXPECT_NEAR(script.moves[0].duration_s, 1.0f, 0.5f);
  EXPECT_EQ(script.moves[2].kind, Move::Kind::kIdle);
  EXPECT_NEAR(script.moves[2].duration_s, 1.5f, 0.5f);
  const Move& follow = script.moves[1];
  ASSERT_EQ(follow.kind, Move::Kind::kFollow);
  EXPECT_EQ(follow.gait, gait);
  EXPECT_GE(follow.route.size(), 3u);
  EXPECT_LE(follow.route.size(), 5u);
  Vec2 from = script.start;
  Vec2 previous_leg = Vec2::Zero();
  for (size_t i = 0; i < follow.route.size(); ++i) {
    const Vec2 leg = follow.route[i] - from;
    EXPECT_GE(leg.norm(), min_leg) << i;
    EXPECT_LE(leg.norm(), max_leg) << i;
    if (i == 0) {
      // Sets off walking: no turn on the spot first.
      EXPECT_LE(std::abs(TurnBetween(Heading(script.start_yaw), leg)), 45.0f * kDegrees + 1e-4f);
    } else {
      EXPECT_LE(std::abs(TurnBetween(previous_leg, leg)), 120.0f * kDegrees + 1e-4f) << i;
    }
    previous_leg = leg;
    from = follow.route[i];
  }
}

TEST(WalkScenarioTest, WalksThreeToFiveLegsWithBoundedTurns) {
  for (uint64_t seed = 0; seed < 50; ++seed) {
    SCOPED_TRACE(seed);
    ExpectRouteShape(Build(Scenario::kWalk, seed), Gait::kWalk, 2.0f, 5.0f);
  }
}

TEST(RunScenarioTest, RunsTheSameShapeWithLongerLegs) {
  for (uint64_t seed = 0; seed < 50; ++seed) {
    SCOPED_TRACE(seed);
    ExpectRouteShape(Build(Scenario::kRun, seed), Gait::kRun, 3.0f, 6.0f);
  }
}

TEST(TurnScenarioTest, TurnsBothWaysWithShortWalksBetween) {
  for (uint64_t seed = 0; seed < 50; ++seed) {
    SCOPED_TRACE(seed);
    const LocomotionScript script = Build(Scenario::kTurn, seed);
    ASSERT_GE(script.moves.size(), 4u);
    EXPECT_EQ(script.moves.front().kind, Move::Kind::kIdle);
    EXPECT_EQ(script.moves.back().kind, Move::Kind::kIdle);
    float heading = script.start_yaw;
    Vec2 position = script.start;
    int left = 0, right = 0;
    for (size_t i = 1; i + 1 < script.moves.size(); ++i) {
      const Move& move = script.moves[i];
      if (i % 2 == 1) {
        ASSERT_EQ(move.kind, Move::Kind::kTurn) << i;
        const float turn = move.yaw - heading;
        EXPECT_GE(std::abs(turn), 90.0f * kDegrees) << i;
        EXPECT_LT(std::abs(turn), kPi) << i;
        (turn > 0 ? left : right) += 1;
        heading = move.yaw;
      } else {
        ASSERT_EQ(move.kind, Move::Kind::kFollow) << i;
        EXPECT_EQ(move.gait, Gait::kWalk);
        ASSERT_EQ(move.route.size(), 1u);
        const Vec2 leg = move.route[0] - position;
        EXPECT_GE(leg.norm(), 1.5f);
        EXPECT_LE(leg.norm(), 3.0f);
        // Straight ahead after the turn: no second turn on the spot.
        EXPECT_NEAR(TurnBetween(Heading(heading), leg), 0.0f, 1e-3f);
        position = move.route[0];
      }
    }
    EXPECT_GT(left, 0);
    EXPECT_GT(right, 0);
  }
}

TEST(MixedScenarioTest, WalksRunsAndWalksWithoutStopping) {
  for (uint64_t seed = 0; seed < 50; ++seed) {
    SCOPED_TRACE(seed);
    const LocomotionScript script = Build(Scenario::kMixed, seed);
    ASSERT_EQ(script.moves.size(), 5u);
    EXPECT_EQ(script.moves[0].kind, Move::Kind::kIdle);
    EXPECT_EQ(script.moves[4].kind, Move::Kind::kIdle);
    const Gait gaits[] = {Gait::kWalk, Gait::kRun, Gait::kWalk};
    for (int i = 0; i < 3; ++i) {
      const Move& move = script.moves[1 + i];
      ASSERT_EQ(move.kind, Move::Kind::kFollow) << i;
      EXPECT_EQ(move.gait, gaits[i]) << i;
      EXPECT_FALSE(move.route.empty());
    }
    // The run is long enough to reach running pace.
    Vec2 from = script.moves[1].route.back();
    float run_length = 0.0f;
    for (const Vec2& p : script.moves[2].route) {
      run_length += (p - from).norm();
      from = p;
    }
    EXPECT_GE(run_length, 8.0f);
  }
}

// ---------------------------------------------------------------------------
// kRoom, against a navmesh built as scenarios.h describes.

class RoomScenarioTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::ifstream(std::string(furniture::kDefaultCc0Library)).good()) return;
    absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
        furniture::Catalog::Open(std::string(furniture::kDefaultCc0Library));
    ASSERT_TRUE(catalog.ok()) << catalog.status();
    absl::StatusOr<std::vector<furniture::PlacedObject>> room = furniture::BuildDemoRoom(**catalog);
    ASSERT_TRUE(room.ok()) << room.status();
    absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
        scene::Scene::Build(furniture::ToObjectInputs(*room), scene::SceneBuildOptions{});
    ASSERT_TRUE(scene.ok()) << scene.status();
    nav::AgentParams agent;
    agent.radius = kRoomAgentRadius;
    absl::StatusOr<std::unique_ptr<const nav::NavMesh>> navmesh =
        nav::NavMesh::Build(nav::NavInputFromScene(**scene), agent);
    ASSERT_TRUE(navmesh.ok()) << navmesh.status();
    navmesh_ = std::move(navmesh).value().release();
  }
  static void TearDownTestSuite() {
    delete navmesh_;
    navmesh_ = nullptr;
  }
  void SetUp() override {
    if (!std::ifstream(std::string(furniture::kDefaultCc0Library)).good()) {
      GTEST_SKIP() << furniture::kDefaultCc0Library << " is not installed";
    }
    ASSERT_NE(navmesh_, nullptr);
  }
  static nav::Vec3 OnFloor(const Vec2& p) { return nav::Vec3(p.x(), 0.0f, p.y()); }

  static const nav::NavMesh* navmesh_;
};
const nav::NavMesh* RoomScenarioTest::navmesh_ = nullptr;

TEST_F(RoomScenarioTest, IsDeterministicAndDiffersAcrossRouteSeeds) {
  const LocomotionScript a = Build(Scenario::kRoom, 1);
  EXPECT_TRUE(SameScript(a, Build(Scenario::kRoom, 1)));
  LocomotionScript b = Build(Scenario::kRoom, 2);
  b.sequence_id = a.sequence_id;
  EXPECT_FALSE(SameScript(a, b));
  EXPECT_EQ(a.sequence_id, "room-route-1");
}

TEST_F(RoomScenarioTest, RoutesAreTheNavmeshPathsBetweenFreePoints) {
  for (uint64_t seed : {1ull, 2ull, 3ull, 4ull}) {
    SCOPED_TRACE(seed);
    const LocomotionScript script = Build(Scenario::kRoom, seed);
    ASSERT_TRUE(ValidateScript(script).ok()) << ValidateScript(script);
    EXPECT_EQ(script.floor_height, 0.0f);
    EXPECT_LE(std::abs(script.start.x()), furniture::kDemoRoomWidth / 2);
    EXPECT_LE(std::abs(script.start.y()), furniture::kDemoRoomDepth / 2);
    ASSERT_GE(script.moves.size(), 2u);
    EXPECT_EQ(script.moves.front().kind, Move::Kind::kIdle);
    EXPECT_EQ(script.moves.back().kind, Move::Kind::kIdle);

    Vec2 from = script.start;
    int destinations = 0;
    for (const Move& move : script.moves) {
      if (move.kind != Move::Kind::kFollow) continue;
      ++destinations;
      EXPECT_EQ(move.gait, Gait::kWalk);
      ASSERT_FALSE(move.route.empty());
      if (destinations == 1) {
        const Vec2 first_leg = move.route.front() - script.start;
        EXPECT_NEAR(Wrap(std::atan2(first_leg.x(), first_leg.y()) - script.start_yaw), 0.0f, 1e-4f);
      }
      absl::StatusOr<nav::Path> path =
          navmesh_->FindPath(OnFloor(from), OnFloor(move.route.back()));
      ASSERT_TRUE(path.ok()) << path.status();
      EXPECT_FALSE(path->partial);
      EXPECT_GE(path->length, kRoomMinLegLength);
      const Vec2 path_start(path->waypoints.front().x(), path->waypoints.front().z());
      EXPECT_LT((path_start - from).norm(), 1e-4f) << "the route starts on the navmesh";
      // The route is the path's waypoints after the start, except points
      // within 1 cm of their neighbours.
      size_t k = 0;
      Vec2 last_kept = from;
      for (size_t i = 1; i < path->waypoints.size(); ++i) {
        const Vec2 w(path->waypoints[i].x(), path->waypoints[i].z());
        if (k < move.route.size() && (w - move.route[k]).norm() < 1e-4f) {
          last_kept = w;
          ++k;
        } else {
          // Dropped: too close to the point kept before it, or to the end
          // that replaced it.
          const bool near_kept = (w - last_kept).norm() < 0.01f;
          const bool near_next = k < move.route.size() && (w - move.route[k]).norm() < 0.01f;
          EXPECT_TRUE(near_kept || near_next) << "waypoint " << i << " missing from the route";
        }
      }
      EXPECT_EQ(k, move.route.size()) << "route points not on the path";
      from = move.route.back();
    }
    EXPECT_GE(destinations, 2);
    EXPECT_LE(destinations, 3);
  }
}

}  // namespace
}  // namespace samp::studio
