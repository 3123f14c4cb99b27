#include "core/furniture/seats.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::furniture {
namespace {

using geometry::Vec3;
using scene::ObjectCategory;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;

// ---------------------------------------------------------------------------
// Hand-built furniture: boxes, so that every expected number follows from
// the dimensions written here.

// Appends the closed box [min, max] (faces counter-clockwise from outside).
void AddBox(scene::TriangleMesh* mesh, const Vec3& min, const Vec3& max) {
  const uint32_t base = static_cast<uint32_t>(mesh->vertices.size());
  for (int i = 0; i < 8; ++i) {
    mesh->vertices.emplace_back((i & 1) ? max.x() : min.x(), (i & 2) ? max.y() : min.y(),
                                (i & 4) ? max.z() : min.z());
  }
  const std::array<std::array<uint32_t, 3>, 12> faces = {{{0, 4, 6},
                                                          {0, 6, 2},
                                                          {1, 3, 7},
                                                          {1, 7, 5},
                                                          {0, 1, 5},
                                                          {0, 5, 4},
                                                          {2, 6, 7},
                                                          {2, 7, 3},
                                                          {0, 2, 3},
                                                          {0, 3, 1},
                                                          {4, 5, 7},
                                                          {4, 7, 6}}};
  for (const auto& f : faces) mesh->triangles.push_back({base + f[0], base + f[1], base + f[2]});
}

// Four 3 cm legs under the footprint [x0, x1] x [z0, z1], up to `top`.
void AddLegs(scene::TriangleMesh* mesh, float x0, float x1, float z0, float z1, float top) {
  constexpr float kLeg = 0.03f;
  for (float x : {x0, x1 - kLeg}) {
    for (float z : {z0, z1 - kLeg}) AddBox(mesh, Vec3(x, 0, z), Vec3(x + kLeg, top, z + kLeg));
  }
}

// A chair: a 0.44 x 0.44 m seat whose top is at 0.45 m, a back 0.03 m thick
// behind it (toward -z) rising to 0.90 m.
scene::TriangleMesh BoxChair() {
  scene::TriangleMesh mesh;
  AddLegs(&mesh, -0.22f, 0.22f, -0.25f, 0.22f, 0.40f);
  AddBox(&mesh, Vec3(-0.22f, 0.40f, -0.22f), Vec3(0.22f, 0.45f, 0.22f));
  AddBox(&mesh, Vec3(-0.22f, 0.40f, -0.25f), Vec3(0.22f, 0.90f, -0.22f));
  return mesh;
}

// A sofa: seat 2.0 x 0.6 m, top at 0.45 m; back behind it to 0.85 m; arms
// 0.15 m wide to 0.65 m.
scene::TriangleMesh BoxSofa() {
  scene::TriangleMesh mesh;
  AddBox(&mesh, Vec3(-1.0f, 0.10f, -0.30f), Vec3(1.0f, 0.45f, 0.30f));
  AddBox(&mesh, Vec3(-1.15f, 0.10f, -0.45f), Vec3(1.15f, 0.85f, -0.30f));
  AddBox(&mesh, Vec3(-1.15f, 0.10f, -0.30f), Vec3(-1.0f, 0.65f, 0.30f));
  AddBox(&mesh, Vec3(1.0f, 0.10f, -0.30f), Vec3(1.15f, 0.65f, 0.30f));
  AddLegs(&mesh, -1.15f, 1.15f, -0.45f, 0.30f, 0.10f);
  return mesh;
}

// A backless bench 1.6 x 0.4 m, top at 0.45 m.
scene::TriangleMesh BoxBench() {
  scene::TriangleMesh mesh;
  AddLegs(&mesh, -0.8f, 0.8f, -0.2f, 0.2f, 0.40f);
  AddBox(&mesh, Vec3(-0.8f, 0.40f, -0.2f), Vec3(0.8f, 0.45f, 0.2f));
  return mesh;
}

// A backless stool 0.35 x 0.35 m, top at 0.60 m.
scene::TriangleMesh BoxStool() {
  scene::TriangleMesh mesh;
  AddLegs(&mesh, -0.175f, 0.175f, -0.175f, 0.175f, 0.57f);
  AddBox(&mesh, Vec3(-0.175f, 0.57f, -0.175f), Vec3(0.175f, 0.60f, 0.175f));
  return mesh;
}

// BoxChair with an armrest on each side: boxes x = +-(0.22..0.28), from
// the back to z = 0.20, tops at 0.65 m (0.20 m above the seat).
scene::TriangleMesh BoxArmchair() {
  scene::TriangleMesh mesh = BoxChair();
  AddBox(&mesh, Vec3(-0.28f, 0.40f, -0.25f), Vec3(-0.22f, 0.65f, 0.20f));
  AddBox(&mesh, Vec3(0.22f, 0.40f, -0.25f), Vec3(0.28f, 0.65f, 0.20f));
  return mesh;
}

// A backless bar stool 0.40 x 0.40 m, top at 0.75 m, on four legs, with a
// 3 cm rung between the legs on each side, tops at 0.25 m (`all_sides`) or
// only one in front (+z).
scene::TriangleMesh BoxBarStool(bool all_sides) {
  scene::TriangleMesh mesh;
  AddLegs(&mesh, -0.2f, 0.2f, -0.2f, 0.2f, 0.72f);
  AddBox(&mesh, Vec3(-0.2f, 0.72f, -0.2f), Vec3(0.2f, 0.75f, 0.2f));
  AddBox(&mesh, Vec3(-0.17f, 0.22f, 0.17f), Vec3(0.17f, 0.25f, 0.20f));
  if (all_sides) {
    AddBox(&mesh, Vec3(-0.17f, 0.22f, -0.20f), Vec3(0.17f, 0.25f, -0.17f));
    AddBox(&mesh, Vec3(-0.20f, 0.22f, -0.17f), Vec3(-0.17f, 0.25f, 0.17f));
    AddBox(&mesh, Vec3(0.17f, 0.22f, -0.17f), Vec3(0.20f, 0.25f, 0.17f));
  }
  return mesh;
}

// A single bed: a 0.9 x 2.0 m mattress, top at 0.50 m, headboard at -z to
// 1.0 m.
scene::TriangleMesh BoxBed() {
  scene::TriangleMesh mesh;
  AddBox(&mesh, Vec3(-0.45f, 0.20f, -1.0f), Vec3(0.45f, 0.50f, 1.0f));
  AddBox(&mesh, Vec3(-0.45f, 0.0f, -1.05f), Vec3(0.45f, 1.0f, -1.0f));
  AddLegs(&mesh, -0.45f, 0.45f, -1.0f, 1.0f, 0.20f);
  return mesh;
}

std::vector<InteractionGoal> Only(const std::vector<InteractionGoal>& goals, GoalAction action) {
  std::vector<InteractionGoal> out;
  for (const InteractionGoal& g : goals) {
    if (g.action == action) out.push_back(g);
  }
  return out;
}

std::vector<float> SortedX(const std::vector<InteractionGoal>& goals) {
  std::vector<float> x;
  for (const InteractionGoal& g : goals) x.push_back(g.position.x());
  std::sort(x.begin(), x.end());
  return x;
}

float Degrees(const Vec3& a, const Vec3& b) {
  return static_cast<float>(std::acos(std::clamp(a.dot(b), -1.0f, 1.0f)) * 180 / M_PI);
}

TEST(FindGoalsTest, BoxChairHasOneGoalInFrontOfItsBack) {
  absl::StatusOr<std::vector<InteractionGoal>> goals =
      FindGoals(BoxChair(), ObjectCategory::kChair);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 1u);
  const InteractionGoal& g = (*goals)[0];
  EXPECT_EQ(g.action, GoalAction::kSit);
  EXPECT_TRUE(g.has_back);
  EXPECT_FALSE(g.any_direction);
  EXPECT_NEAR(g.surface_height, 0.45f, 0.01f);
  EXPECT_NEAR(g.position.y(), 0.45f + kPelvisAboveSurface, 0.01f);
  EXPECT_NEAR(g.position.x(), 0.0f, 0.02f);
  // The back's face is at z = -0.22; the pelvis rests 0.12-0.20 m in front.
  EXPECT_GE(g.position.z(), -0.22f + 0.10f);
  EXPECT_LE(g.position.z(), -0.22f + 0.22f);
  EXPECT_LT(Degrees(g.forward, Vec3::UnitZ()), 3.0f);
}

// The seat's front as a person about to sit sees it: where the surface
// under the body's midline and 0.12 m to each side ends.
TEST(SeatFrontDistanceTest, MeasuresToTheSeatsFrontEdgeAlongTheFacing) {
  InteractionGoal goal;
  goal.action = GoalAction::kSit;
  goal.surface_height = 0.45f;
  goal.position = Vec3(0.0f, 0.55f, -0.05f);
  goal.forward = Vec3::UnitZ();
  // BoxChair's seat runs to z = 0.22: 0.27 m ahead, to the probes' 2 cm.
  EXPECT_NEAR(SeatFrontDistance(BoxChair(), goal, Vec3::UnitZ()), 0.28f, 0.021f);
  // A deep seat: a 0.9 m cushion at the same height.
  scene::TriangleMesh deep;
  AddBox(&deep, Vec3(-0.3f, 0.0f, -0.3f), Vec3(0.3f, 0.45f, 0.6f));
  EXPECT_NEAR(SeatFrontDistance(deep, goal, Vec3::UnitZ()), 0.66f, 0.021f);
  // A seat narrower than the probes still counts while the middle is on it.
  scene::TriangleMesh strip;
  AddBox(&strip, Vec3(-0.05f, 0.0f, -0.3f), Vec3(0.05f, 0.45f, 0.3f));
  EXPECT_NEAR(SeatFrontDistance(strip, goal, Vec3::UnitZ()), 0.36f, 0.021f);
  // Backwards there is no seat behind a pelvis at the back edge beyond the
  // box; a lie goal has none.
  EXPECT_NEAR(SeatFrontDistance(deep, goal, -Vec3::UnitZ()), 0.26f, 0.021f);
  goal.action = GoalAction::kLie;
  EXPECT_EQ(SeatFrontDistance(deep, goal, Vec3::UnitZ()), 0.0f);
}

TEST(FindGoalsTest, BoxChairTurnedAQuarterFacesTheTurnedFront) {
  Eigen::Affine3f turn = Eigen::Affine3f::Identity();
  turn.linear() = Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Vec3::UnitY()).matrix();
  absl::StatusOr<std::vector<InteractionGoal>> goals =
      FindGoals(scene::Transformed(BoxChair(), turn), ObjectCategory::kChair);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 1u);
  // +90 degrees about +Y takes +Z to +X.
  EXPECT_LT(Degrees((*goals)[0].forward, Vec3::UnitX()), 3.0f);
}

TEST(FindGoalsTest, BoxSofaGetsOneSeatPerHalfMetreAndALieGoal) {
  absl::StatusOr<std::vector<InteractionGoal>> goals = FindGoals(BoxSofa(), ObjectCategory::kSofa);
  ASSERT_TRUE(goals.ok()) << goals.status();
  const std::vector<InteractionGoal> sit = Only(*goals, GoalAction::kSit);
  // 2.0 m between the arms: four seats, centred in 0.5 m slices.
  ASSERT_EQ(sit.size(), 4u);
  const std::vector<float> x = SortedX(sit);
  EXPECT_NEAR(x[0], -0.75f, 0.04f);
  EXPECT_NEAR(x[1], -0.25f, 0.04f);
  EXPECT_NEAR(x[2], 0.25f, 0.04f);
  EXPECT_NEAR(x[3], 0.75f, 0.04f);
  for (const InteractionGoal& g : sit) {
    EXPECT_LT(Degrees(g.forward, Vec3::UnitZ()), 3.0f);
    EXPECT_NEAR(g.surface_height, 0.45f, 0.01f);
  }
  const std::vector<InteractionGoal> lie = Only(*goals, GoalAction::kLie);
  ASSERT_EQ(lie.size(), 1u);
  // Along the seat, head to an arm (both equal: toward -x), the body on
  // the seat's middle.
  EXPECT_LT(Degrees(lie[0].forward, -Vec3::UnitX()), 1.0f);
  EXPECT_NEAR(lie[0].position.z(), 0.0f, 0.03f);
  EXPECT_NEAR(lie[0].head_room + lie[0].foot_room, 2.0f, 0.05f);
}

TEST(FindGoalsTest, BacklessBoxBenchFacesItsFrontWithThreeSeats) {
  absl::StatusOr<std::vector<InteractionGoal>> goals =
      FindGoals(BoxBench(), ObjectCategory::kBench);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 3u);
  const std::vector<float> x = SortedX(*goals);
  EXPECT_NEAR(x[0], -0.533f, 0.03f);
  EXPECT_NEAR(x[1], 0.0f, 0.03f);
  EXPECT_NEAR(x[2], 0.533f, 0.03f);
  for (const InteractionGoal& g : *goals) {
    EXPECT_FALSE(g.has_back);
    EXPECT_FALSE(g.any_direction);
    EXPECT_LT(Degrees(g.forward, Vec3::UnitZ()), 1.0f);
    EXPECT_NEAR(g.position.z(), 0.0f, 0.02f);
  }
}

TEST(FindGoalsTest, BacklessBoxStoolHasOneAnyDirectionGoal) {
  absl::StatusOr<std::vector<InteractionGoal>> goals =
      FindGoals(BoxStool(), ObjectCategory::kStool);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 1u);
  EXPECT_TRUE((*goals)[0].any_direction);
  EXPECT_NEAR((*goals)[0].position.x(), 0.0f, 0.02f);
  EXPECT_NEAR((*goals)[0].position.z(), 0.0f, 0.02f);
  EXPECT_NEAR((*goals)[0].surface_height, 0.60f, 0.01f);
}

TEST(FindGoalsTest, BoxBedHasALieGoalWithTheHeadToTheHeadboard) {
  absl::StatusOr<std::vector<InteractionGoal>> goals = FindGoals(BoxBed(), ObjectCategory::kBed);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 1u);  // 0.9 m wide: one person
  const InteractionGoal& g = (*goals)[0];
  EXPECT_EQ(g.action, GoalAction::kLie);
  EXPECT_LT(Degrees(g.forward, -Vec3::UnitZ()), 1.0f);
  EXPECT_NEAR(g.surface_height, 0.50f, 0.01f);
  EXPECT_NEAR(g.position.x(), 0.0f, 0.03f);
  // The mattress runs from z = -1 (headboard) to +1.
  EXPECT_NEAR(g.position.z() - g.head_room, -1.0f, 0.03f);
  EXPECT_NEAR(g.position.z() + g.foot_room, 1.0f, 0.03f);
  EXPECT_GE(g.foot_room, 0.7f);
}

TEST(FindGoalsTest, BoxArmchairHasArmrestsAndThePlainChairNone) {
  absl::StatusOr<std::vector<InteractionGoal>> goals =
      FindGoals(BoxArmchair(), ObjectCategory::kArmchair);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 1u);
  const InteractionGoal& g = (*goals)[0];
  EXPECT_NEAR(g.position.x(), 0.0f, 0.02f);
  EXPECT_NEAR(g.armrest_height, 0.65f, 0.01f);
  // The armrests' middles are at x = +-0.25.
  EXPECT_NEAR(g.armrest_half_width, 0.25f, 0.015f);
  EXPECT_EQ(g.rung_height, 0.0f);  // a 0.45 m seat: the feet are on the floor

  goals = FindGoals(BoxChair(), ObjectCategory::kChair);
  ASSERT_TRUE(goals.ok()) << goals.status();
  EXPECT_EQ((*goals)[0].armrest_height, 0.0f);
  EXPECT_EQ((*goals)[0].armrest_half_width, 0.0f);
}

TEST(FindGoalsTest, BoxSofaSeatsHaveAtMostOneArmrestSoNone) {
  // The end seats have an arm on one side only, the middle ones none.
  absl::StatusOr<std::vector<InteractionGoal>> goals = FindGoals(BoxSofa(), ObjectCategory::kSofa);
  ASSERT_TRUE(goals.ok()) << goals.status();
  for (const InteractionGoal& g : *goals) {
    EXPECT_EQ(g.armrest_height, 0.0f) << g.position.x();
    EXPECT_EQ(g.rung_height, 0.0f) << g.position.x();
  }
}

TEST(FindGoalsTest, BoxBarStoolWithRungsAllRoundHasAnAnyDirectionRung) {
  absl::StatusOr<std::vector<InteractionGoal>> goals =
      FindGoals(BoxBarStool(true), ObjectCategory::kStool);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 1u);
  const InteractionGoal& g = (*goals)[0];
  EXPECT_TRUE(g.any_direction);
  EXPECT_NEAR(g.surface_height, 0.75f, 0.01f);
  EXPECT_NEAR(g.rung_height, 0.25f, 0.01f);
  // The front rung spans z = 0.17..0.20 ahead of the pelvis at z = 0.
  EXPECT_NEAR(g.rung_distance, 0.19f, 0.02f);
  EXPECT_EQ(g.armrest_height, 0.0f);
}

TEST(FindGoalsTest, AnyDirectionStoolWithOneRungHasNone) {
  // Turned a quarter, the person would have no rung under the feet.
  absl::StatusOr<std::vector<InteractionGoal>> goals =
      FindGoals(BoxBarStool(false), ObjectCategory::kStool);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 1u);
  EXPECT_TRUE((*goals)[0].any_direction);
  EXPECT_EQ((*goals)[0].rung_height, 0.0f);
  EXPECT_EQ((*goals)[0].rung_distance, 0.0f);
}

TEST(FindGoalsTest, IsDeterministic) {
  const scene::TriangleMesh sofa = BoxSofa();
  absl::StatusOr<std::vector<InteractionGoal>> a = FindGoals(sofa, ObjectCategory::kSofa);
  absl::StatusOr<std::vector<InteractionGoal>> b = FindGoals(sofa, ObjectCategory::kSofa);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), b->size());
  for (size_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ((*a)[i].position, (*b)[i].position);
    EXPECT_EQ((*a)[i].forward, (*b)[i].forward);
  }
}

TEST(FindGoalsTest, RejectsCategoriesWithoutGoalsAndSaysWhyNothingFits) {
  EXPECT_EQ(FindGoals(BoxChair(), ObjectCategory::kTable).status().code(),
            absl::StatusCode::kInvalidArgument);
  // A slab 5 cm high is below any seat.
  scene::TriangleMesh mat;
  AddBox(&mat, Vec3(-0.5f, 0, -1), Vec3(0.5f, 0.05f, 1));
  absl::StatusOr<std::vector<InteractionGoal>> goals = FindGoals(mat, ObjectCategory::kChair);
  EXPECT_EQ(goals.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(goals.status().message(), HasSubstr("no near-horizontal surface"));
  // The bench has no back, so it is no chair.
  goals = FindGoals(BoxBench(), ObjectCategory::kChair);
  EXPECT_EQ(goals.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(goals.status().message(), HasSubstr("no back"));
}

TEST(CheckGoalTest, AcceptsTheFoundGoalAndRejectsItMovedTurnedOrLifted) {
  const scene::TriangleMesh chair = BoxChair();
  absl::StatusOr<std::vector<InteractionGoal>> goals = FindGoals(chair, ObjectCategory::kChair);
  ASSERT_TRUE(goals.ok()) << goals.status();
  const InteractionGoal found = (*goals)[0];
  EXPECT_TRUE(CheckGoal(chair, ObjectCategory::kChair, found).ok());

  InteractionGoal off_seat = found;
  off_seat.position.z() += 0.40f;  // in front of the chair, over the floor
  absl::Status status = CheckGoal(chair, ObjectCategory::kChair, off_seat);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("no surface"));

  InteractionGoal facing_back = found;
  facing_back.forward = -found.forward;
  status = CheckGoal(chair, ObjectCategory::kChair, facing_back);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("thighs"));

  InteractionGoal hovering = found;
  hovering.position.y() += 0.3f;
  EXPECT_EQ(CheckGoal(chair, ObjectCategory::kChair, hovering).code(),
            absl::StatusCode::kFailedPrecondition);

  InteractionGoal in_the_back = found;
  in_the_back.position.z() = -0.22f;
  status = CheckGoal(chair, ObjectCategory::kChair, in_the_back);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("inside the seated body"));
}

TEST(CheckGoalTest, RequiresABackOnlyWhereThereShouldBeOne) {
  // The bench's goal is fine on a bench, but a chair needs a back.
  const scene::TriangleMesh bench = BoxBench();
  absl::StatusOr<std::vector<InteractionGoal>> goals = FindGoals(bench, ObjectCategory::kBench);
  ASSERT_TRUE(goals.ok()) << goals.status();
  EXPECT_TRUE(CheckGoal(bench, ObjectCategory::kBench, (*goals)[0]).ok());
  absl::Status status = CheckGoal(bench, ObjectCategory::kChair, (*goals)[0]);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("no back"));
}

TEST(CheckGoalTest, ChecksTheLyingBodyAlongTheBed) {
  const scene::TriangleMesh bed = BoxBed();
  absl::StatusOr<std::vector<InteractionGoal>> goals = FindGoals(bed, ObjectCategory::kBed);
  ASSERT_TRUE(goals.ok()) << goals.status();
  InteractionGoal goal = (*goals)[0];
  EXPECT_TRUE(CheckGoal(bed, ObjectCategory::kBed, goal).ok());
  // Claiming more room at the feet than the mattress has.
  goal.foot_room += 0.6f;
  EXPECT_EQ(CheckGoal(bed, ObjectCategory::kBed, goal).code(),
            absl::StatusCode::kFailedPrecondition);
  // Head into the headboard.
  goal = (*goals)[0];
  goal.position.z() = -0.9f;
  EXPECT_EQ(CheckGoal(bed, ObjectCategory::kBed, goal).code(),
            absl::StatusCode::kFailedPrecondition);
}

TEST(CheckGoalTest, RejectsMalformedGoals) {
  InteractionGoal goal;
  goal.forward = Vec3(1, 0, 1);  // not unit
  EXPECT_EQ(CheckGoal(BoxChair(), ObjectCategory::kChair, goal).code(),
            absl::StatusCode::kInvalidArgument);
  goal.forward = Vec3::UnitZ();
  EXPECT_EQ(CheckGoal(BoxChair(), ObjectCategory::kObstacle, goal).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(CheckGoalTest, ChecksArmrestsWhereTheGoalClaimsThem) {
  const scene::TriangleMesh armchair = BoxArmchair();
  absl::StatusOr<std::vector<InteractionGoal>> goals =
      FindGoals(armchair, ObjectCategory::kArmchair);
  ASSERT_TRUE(goals.ok()) << goals.status();
  const InteractionGoal found = (*goals)[0];
  ASSERT_GT(found.armrest_height, 0.0f);
  EXPECT_TRUE(CheckGoal(armchair, ObjectCategory::kArmchair, found).ok());

  InteractionGoal higher = found;
  higher.armrest_height += 0.05f;
  absl::Status status = CheckGoal(armchair, ObjectCategory::kArmchair, higher);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("no armrest top"));
  InteractionGoal wider = found;
  wider.armrest_half_width = 0.40f;  // past the arms, over the floor
  EXPECT_EQ(CheckGoal(armchair, ObjectCategory::kArmchair, wider).code(),
            absl::StatusCode::kFailedPrecondition);

  // The plain chair's goal with made-up armrests.
  const scene::TriangleMesh chair = BoxChair();
  goals = FindGoals(chair, ObjectCategory::kChair);
  ASSERT_TRUE(goals.ok()) << goals.status();
  InteractionGoal made_up = (*goals)[0];
  made_up.armrest_height = 0.65f;
  made_up.armrest_half_width = 0.25f;
  status = CheckGoal(chair, ObjectCategory::kChair, made_up);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("no armrest top"));

  InteractionGoal half_set = found;
  half_set.armrest_half_width = 0;
  EXPECT_EQ(CheckGoal(armchair, ObjectCategory::kArmchair, half_set).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(CheckGoalTest, ChecksTheRungWhereTheGoalClaimsOne) {
  const scene::TriangleMesh stool = BoxBarStool(true);
  absl::StatusOr<std::vector<InteractionGoal>> goals = FindGoals(stool, ObjectCategory::kStool);
  ASSERT_TRUE(goals.ok()) << goals.status();
  const InteractionGoal found = (*goals)[0];
  ASSERT_GT(found.rung_height, 0.0f);
  EXPECT_TRUE(CheckGoal(stool, ObjectCategory::kStool, found).ok());

  InteractionGoal higher = found;
  higher.rung_height = 0.35f;
  absl::Status status = CheckGoal(stool, ObjectCategory::kStool, higher);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("no rung top"));
  InteractionGoal farther = found;
  farther.rung_distance = 0.35f;  // the rung is at 0.17..0.20
  EXPECT_EQ(CheckGoal(stool, ObjectCategory::kStool, farther).code(),
            absl::StatusCode::kFailedPrecondition);

  // The front-only stool has no rung behind or beside a person turned away.
  const scene::TriangleMesh front_only = BoxBarStool(false);
  EXPECT_EQ(CheckGoal(front_only, ObjectCategory::kStool, found).code(),
            absl::StatusCode::kFailedPrecondition);
  InteractionGoal facing_front = found;
  facing_front.any_direction = false;
  EXPECT_TRUE(CheckGoal(front_only, ObjectCategory::kStool, facing_front).ok());
  // Legs alone are no rung.
  const scene::TriangleMesh legs_only = BoxStool();
  goals = FindGoals(legs_only, ObjectCategory::kStool);
  ASSERT_TRUE(goals.ok()) << goals.status();
  InteractionGoal on_legs = (*goals)[0];
  on_legs.rung_height = 0.25f;
  EXPECT_EQ(CheckGoal(legs_only, ObjectCategory::kStool, on_legs).code(),
            absl::StatusCode::kFailedPrecondition);

  InteractionGoal negative = found;
  negative.rung_height = -0.2f;
  EXPECT_EQ(CheckGoal(stool, ObjectCategory::kStool, negative).code(),
            absl::StatusCode::kInvalidArgument);
  InteractionGoal distance_only = found;
  distance_only.rung_height = 0;
  EXPECT_EQ(CheckGoal(stool, ObjectCategory::kStool, distance_only).code(),
            absl::StatusCode::kInvalidArgument);
}

// ---------------------------------------------------------------------------
// Categorisation and exclusions.

CatalogEntry Entry(std::string id, std::string name, std::string tags = "") {
  CatalogEntry entry;
  entry.id = std::move(id);
  entry.short_id = entry.id.substr(entry.id.rfind('#') + 1);
  entry.name = std::move(name);
  entry.tags = std::move(tags);
  return entry;
}

TEST(CategoriseEntryTest, KnowsTheSeatsOfTheCc0Library) {
  const std::map<std::string, ObjectCategory> expected = {
      {"chair2", ObjectCategory::kChair},
      {"oakChair", ObjectCategory::kChair},
      {"armchair2", ObjectCategory::kArmchair},
      {"modernArmchair", ObjectCategory::kArmchair},
      {"stool2", ObjectCategory::kStool},
      {"foldingChair", ObjectCategory::kStool},  // a backless camp stool
      {"bench", ObjectCategory::kBench},
      {"pianoBench", ObjectCategory::kBench},
      {"sofa2", ObjectCategory::kSofa},
      {"couch", ObjectCategory::kSofa},
      {"sofa", ObjectCategory::kLShapedSofa},  // named "Corner sofa"
      {"L_shaped_sofa", ObjectCategory::kLShapedSofa},
      {"couch2", ObjectCategory::kLShapedSofa},
      {"bed2", ObjectCategory::kBed},
      {"bed3", ObjectCategory::kBed},
      {"babyRockingBed", ObjectCategory::kObstacle},  // a crib
      {"oakTable", ObjectCategory::kTable},
      {"bedsideTable2", ObjectCategory::kTable},
      {"poolTable", ObjectCategory::kObstacle},
  };
  for (const auto& [short_id, category] : expected) {
    EXPECT_EQ(CategoriseEntry(Entry("Blend Swap CC-0#" + short_id, "anything")), category)
        << short_id;
  }
}

TEST(CategoriseEntryTest, OtherLibrariesGoByTheNamesHeadNoun) {
  auto category = [](std::string name, std::string tags = "") {
    return CategoriseEntry(Entry("Other library#x", std::move(name), std::move(tags)));
  };
  EXPECT_EQ(category("Chair with cushion"), ObjectCategory::kChair);
  EXPECT_EQ(category("Office armchair"), ObjectCategory::kArmchair);
  EXPECT_EQ(category("Bar stool"), ObjectCategory::kStool);
  EXPECT_EQ(category("Garden bench"), ObjectCategory::kBench);
  EXPECT_EQ(category("Couch"), ObjectCategory::kSofa);
  EXPECT_EQ(category("Corner sofa"), ObjectCategory::kLShapedSofa);
  EXPECT_EQ(category("Couch", "Sofa, Corner"), ObjectCategory::kLShapedSofa);
  EXPECT_EQ(category("Double bed"), ObjectCategory::kBed);
  EXPECT_EQ(category("Baby bed"), ObjectCategory::kObstacle);
  EXPECT_EQ(category("Bedside table"), ObjectCategory::kTable);
  EXPECT_EQ(category("Desk"), ObjectCategory::kTable);
  EXPECT_EQ(category("Table fan"), ObjectCategory::kObstacle);
  EXPECT_EQ(category("Bookcase"), ObjectCategory::kObstacle);
  // The CC0 table is for the CC0 library only.
  EXPECT_EQ(CategoriseEntry(Entry("Other library#foldingChair", "Folding chair")),
            ObjectCategory::kChair);
}

TEST(ExclusionReasonTest, LeavesOutTheCcByWinchesterPieces) {
  EXPECT_THAT(ExclusionReason(Entry("Blend Swap CC-0#winchesterArmchair", "Winchester armchair")),
              HasSubstr("CC-BY"));
  EXPECT_THAT(ExclusionReason(Entry("Blend Swap CC-0#winchesterSofa", "Winchester sofa")),
              HasSubstr("CC-BY"));
  EXPECT_EQ(ExclusionReason(Entry("Blend Swap CC-0#sofa2", "Sofa")), "");
}

// ---------------------------------------------------------------------------
// Debian's CC0 library (package sweethome3d-furniture).

class Cc0LibraryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::ifstream(std::string(kDefaultCc0Library)).good()) return;
    absl::StatusOr<std::unique_ptr<Catalog>> opened =
        Catalog::Open(std::string(kDefaultCc0Library));
    if (opened.ok()) catalog_ = opened->release();
  }
  static void TearDownTestSuite() {
    delete catalog_;
    catalog_ = nullptr;
  }
  void SetUp() override {
    if (!std::ifstream(std::string(kDefaultCc0Library)).good()) {
      GTEST_SKIP() << kDefaultCc0Library << " is missing (Debian package sweethome3d-furniture)";
    }
    ASSERT_NE(catalog_, nullptr) << "the CC0 library exists but does not open";
  }

  static const CatalogEntry& EntryOf(std::string_view short_id) {
    const CatalogEntry* entry = catalog_->Find(short_id);
    if (entry == nullptr) ADD_FAILURE() << "no catalog entry " << short_id;
    return *entry;
  }
  static scene::TriangleMesh Model(std::string_view short_id) {
    absl::StatusOr<scene::TriangleMesh> mesh = catalog_->LoadModel(EntryOf(short_id));
    EXPECT_TRUE(mesh.ok()) << mesh.status();
    return mesh.ok() ? *std::move(mesh) : scene::TriangleMesh{};
  }
  static std::vector<InteractionGoal> Goals(std::string_view short_id) {
    absl::StatusOr<std::vector<InteractionGoal>> goals =
        FindGoals(Model(short_id), CategoriseEntry(EntryOf(short_id)));
    EXPECT_TRUE(goals.ok()) << short_id << ": " << goals.status();
    return goals.ok() ? *std::move(goals) : std::vector<InteractionGoal>{};
  }

  static const Catalog* catalog_;
};
const Catalog* Cc0LibraryTest::catalog_ = nullptr;

// The measured numbers below come from a scratch program that cast vertical
// rays down the rescaled catalog model (the highest hit under 0.6 m, every
// 2 cm along z at the given x) and horizontal rays toward -z at 0.2 m above
// the seat (the back's face) and along x (the armrests' inner faces).

TEST_F(Cc0LibraryTest, Chair2GoalSitsOnTheMeasuredSeat) {
  // chair2: seat top 0.437 m at the seat's centre (0.430 at its rear edge,
  // z = -0.08, to 0.443 at its front, z = +0.22); the back's face at
  // z = -0.154 at 0.64 m; the seat spans x = -0.20..0.20.
  const std::vector<InteractionGoal> goals = Goals("chair2");
  ASSERT_EQ(goals.size(), 1u);
  const InteractionGoal& g = goals[0];
  EXPECT_NEAR(g.surface_height, 0.437f, 0.01f);
  EXPECT_NEAR(g.position.y(), 0.437f + kPelvisAboveSurface, 0.01f);
  EXPECT_NEAR(g.position.x(), 0.0f, 0.03f);
  EXPECT_GE(g.position.z(), -0.154f + 0.10f);
  EXPECT_LE(g.position.z(), -0.154f + 0.22f);
  EXPECT_LT(Degrees(g.forward, Vec3::UnitZ()), 5.0f);
}

TEST_F(Cc0LibraryTest, Sofa2HasTwoSeatsBetweenItsArms) {
  // sofa2: seat cushion top 0.445 m (x = 0.3, z = 0..0.2); armrests' inner
  // faces at x = +-0.639 (at 0.52 m), so 1.28 m of seat: two people, at
  // about x = +-0.32; the back cushion's face at z = +0.003 (0.52 m) to
  // -0.023 (0.64 m).
  const std::vector<InteractionGoal> goals = Goals("sofa2");
  const std::vector<InteractionGoal> sit = Only(goals, GoalAction::kSit);
  ASSERT_EQ(sit.size(), 2u);
  const std::vector<float> x = SortedX(sit);
  EXPECT_NEAR(x[0], -0.32f, 0.04f);
  EXPECT_NEAR(x[1], 0.32f, 0.04f);
  for (const InteractionGoal& g : sit) {
    EXPECT_NEAR(g.surface_height, 0.445f, 0.01f);
    EXPECT_GE(g.position.z(), 0.003f + 0.10f);
    EXPECT_LE(g.position.z(), 0.003f + 0.22f);
    EXPECT_LT(Degrees(g.forward, Vec3::UnitZ()), 5.0f);
  }
  // 1.28 m is too short to lie on.
  EXPECT_TRUE(Only(goals, GoalAction::kLie).empty());
}

TEST_F(Cc0LibraryTest, CornerSofaHasGoalsAlongBothArms) {
  // "sofa" (Corner sofa): seat top 0.350 m; the long arm's back face at
  // z = -0.74 (0.55 m high) with its front edge at z = +0.04; the short arm
  // runs along z at x < -0.55 with its back toward -x.
  const std::vector<InteractionGoal> sit = Only(Goals("sofa"), GoalAction::kSit);
  int long_arm = 0, short_arm = 0;
  for (const InteractionGoal& g : sit) {
    EXPECT_NEAR(g.surface_height, 0.350f, 0.015f);
    if (Degrees(g.forward, Vec3::UnitZ()) < 10 && g.position.x() > -0.3f) {
      ++long_arm;
      EXPECT_GE(g.position.z(), -0.74f + 0.10f);
      EXPECT_LE(g.position.z(), -0.74f + 0.25f);
    }
    if (Degrees(g.forward, Vec3::UnitX()) < 10 && g.position.z() > 0.0f) ++short_arm;
  }
  EXPECT_GE(long_arm, 2);
  EXPECT_GE(short_arm, 1);
  EXPECT_GE(sit.size(), 4u);
}

TEST_F(Cc0LibraryTest, SofaWithChaiseHasSeatsAndALieGoal) {
  // L_shaped_sofa: seat 0.39 m, 2.0 m between the arms along x, a chaise at
  // +x toward +z.
  const std::vector<InteractionGoal> goals = Goals("L_shaped_sofa");
  EXPECT_GE(Only(goals, GoalAction::kSit).size(), 3u);
  const std::vector<InteractionGoal> lie = Only(goals, GoalAction::kLie);
  ASSERT_GE(lie.size(), 1u);
  EXPECT_LT(std::abs(lie[0].forward.z()), 0.01f);  // along the seat
  EXPECT_GE(lie[0].foot_room, 0.7f);
}

TEST_F(Cc0LibraryTest, Bed2HasTwoLieGoalsHeadToTheHeadboard) {
  // bed2: duvet top 0.613 m, flat from z = -0.31 to +0.89 at x = 0, pillows
  // up to 0.65 m toward the headboard at -z; 1.45 m wide: two people.
  const std::vector<InteractionGoal> goals = Goals("bed2");
  ASSERT_EQ(goals.size(), 2u);
  const std::vector<float> x = SortedX(goals);
  EXPECT_LT(x[0], -0.2f);
  EXPECT_GT(x[1], 0.2f);
  for (const InteractionGoal& g : goals) {
    EXPECT_EQ(g.action, GoalAction::kLie);
    EXPECT_NEAR(g.surface_height, 0.613f, 0.01f);
    EXPECT_LT(Degrees(g.forward, -Vec3::UnitZ()), 1.0f);
    EXPECT_GT(g.position.z(), -0.31f);
    EXPECT_LT(g.position.z(), 0.2f);
    EXPECT_GE(g.foot_room, 0.9f);
  }
}

TEST_F(Cc0LibraryTest, Stool2IsBacklessAndAnyDirection) {
  // stool2: seat top 0.780 m (the model's top), round, centred.
  const std::vector<InteractionGoal> goals = Goals("stool2");
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_TRUE(goals[0].any_direction);
  EXPECT_NEAR(goals[0].surface_height, 0.780f, 0.01f);
  EXPECT_NEAR(goals[0].position.x(), 0.0f, 0.02f);
  EXPECT_NEAR(goals[0].position.z(), 0.0f, 0.02f);
  // The bar stool "stool" has a low back: one goal, facing away from it.
  const std::vector<InteractionGoal> backed = Goals("stool");
  ASSERT_EQ(backed.size(), 1u);
  EXPECT_FALSE(backed[0].any_direction);
  EXPECT_TRUE(backed[0].has_back);
  EXPECT_LT(Degrees(backed[0].forward, Vec3::UnitZ()), 10.0f);
}

TEST_F(Cc0LibraryTest, Bed3IsScaledByTheVerticesItsTrianglesUse) {
  // bed3's OBJ has stray vertices 3 m away that no face uses; counted, they
  // squashed the bed to half its depth. Its duvet (measured 0.540 m at
  // x = 0.43 and 0.548 m at x = -0.43, z = -0.16; 0.54-0.57 m along x = 0)
  // must span the catalog's 2.28 m depth.
  const scene::TriangleMesh bed = Model("bed3");
  std::vector<bool> used(bed.vertices.size());
  for (const auto& t : bed.triangles) {
    for (uint32_t i : t) used[i] = true;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), false), 0);
  EXPECT_NEAR(bed.Bounds().Size().z(), 2.282f, 1e-3f);
  const std::vector<InteractionGoal> goals = Goals("bed3");
  ASSERT_EQ(goals.size(), 2u);
  for (const InteractionGoal& g : goals) {
    EXPECT_NEAR(g.surface_height, 0.544f, 0.015f);
    EXPECT_GE(g.head_room + g.foot_room, 1.9f);
  }
}

// Armrests and rungs measured with the same scratch program: the highest
// hit of vertical rays every 1 cm across the armrests (at z = 0, 0.1 and
// the end of the forearm, 0.2 m ahead of the pelvis) and along them, and
// across and along each rung.

TEST_F(Cc0LibraryTest, ArmchairsHaveTheMeasuredArmrests) {
  struct Measured {
    std::string_view id;
    float height, half_width;
  };
  const Measured measured[] = {
      // The office chair's pads (x = +-0.22..0.29) rise toward the front:
      // 0.603 m at the pelvis (z = -0.08), 0.632 at z = 0, 0.657 at 0.1,
      // 0.659 at 0.12 (the forearm's end): 0.64 over the forearm.
      {"armchair", 0.64f, 0.255f},
      // A tub chair: the shell's rim, 0.569-0.572 m at x = +-0.435 (the
      // pelvis at x = -0.007), sloping down inside toward the seat.
      {"armchair2", 0.570f, 0.435f},
      // Arms x = +-0.305..0.385, tops 0.585 (z = 0) to 0.597 (z = 0.19).
      {"modernArmchair", 0.592f, 0.345f},
  };
  for (const Measured& m : measured) {
    const std::vector<InteractionGoal> goals = Goals(m.id);
    ASSERT_EQ(goals.size(), 1u) << m.id;
    EXPECT_NEAR(goals[0].armrest_height, m.height, 0.02f) << m.id;
    EXPECT_NEAR(goals[0].armrest_half_width, m.half_width, 0.025f) << m.id;
    EXPECT_EQ(goals[0].rung_height, 0.0f) << m.id;
  }
}

TEST_F(Cc0LibraryTest, ChairsAndSofaSeatsWithoutTwoArmrestsHaveNone) {
  const std::vector<InteractionGoal> chair = Goals("chair2");
  ASSERT_EQ(chair.size(), 1u);
  EXPECT_EQ(chair[0].armrest_height, 0.0f);
  EXPECT_EQ(chair[0].armrest_half_width, 0.0f);
  // sofa2's two seats each have one arm; L_shaped_sofa's middle seat
  // (x = 0.08, between seats at -0.54 and 0.68) none.
  for (std::string_view id : {"sofa2", "L_shaped_sofa"}) {
    const std::vector<InteractionGoal> sit = Only(Goals(id), GoalAction::kSit);
    ASSERT_FALSE(sit.empty()) << id;
    for (const InteractionGoal& g : sit) {
      EXPECT_EQ(g.armrest_height, 0.0f) << id << " at x = " << g.position.x();
    }
  }
}

TEST_F(Cc0LibraryTest, BarStoolsHaveTheMeasuredRungs) {
  struct Measured {
    std::string_view id;
    float height, distance;
  };
  const Measured measured[] = {
      // A curved front bar 0.173-0.201 m (z = 0.235..0.255 at x = 0), the
      // pelvis at z = -0.096.
      {"stool", 0.200f, 0.35f},
      // Rungs on all four sides, tops 0.250 m, the front one z =
      // 0.125..0.145; a second set at 0.470 m is 0.31 m under the seat,
      // farther from where feet hang.
      {"stool2", 0.250f, 0.145f},
      // A small ring, top 0.247-0.254 m, its front bar at z = 0.08 just
      // ahead of the pelvis (z = 0.051).
      {"silla2", 0.253f, 0.03f},
  };
  for (const Measured& m : measured) {
    const std::vector<InteractionGoal> goals = Goals(m.id);
    ASSERT_EQ(goals.size(), 1u) << m.id;
    EXPECT_NEAR(goals[0].rung_height, m.height, 0.02f) << m.id;
    EXPECT_NEAR(goals[0].rung_distance, m.distance, 0.03f) << m.id;
    EXPECT_EQ(goals[0].armrest_height, 0.0f) << m.id;
  }
}

TEST_F(Cc0LibraryTest, CheckGoalRejectsMadeUpArmrestsAndRungs) {
  const scene::TriangleMesh chair = Model("chair2");
  const std::vector<InteractionGoal> goals = Goals("chair2");
  ASSERT_EQ(goals.size(), 1u);
  InteractionGoal armrests = goals[0];
  armrests.armrest_height = goals[0].surface_height + 0.2f;
  armrests.armrest_half_width = 0.25f;
  absl::Status status = CheckGoal(chair, ObjectCategory::kChair, armrests);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("no armrest top"));

  const scene::TriangleMesh stool = Model("stool");
  const std::vector<InteractionGoal> stool_goals = Goals("stool");
  ASSERT_EQ(stool_goals.size(), 1u);
  InteractionGoal rung = stool_goals[0];
  rung.rung_height = 0.35f;
  status = CheckGoal(stool, ObjectCategory::kStool, rung);
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr("no rung top"));
}

TEST_F(Cc0LibraryTest, CheckGoalRejectsTheChair2GoalMovedOrTurned) {
  const scene::TriangleMesh chair = Model("chair2");
  const std::vector<InteractionGoal> goals = Goals("chair2");
  ASSERT_EQ(goals.size(), 1u);
  InteractionGoal moved = goals[0];
  moved.position.z() += 0.5f;
  EXPECT_EQ(CheckGoal(chair, ObjectCategory::kChair, moved).code(),
            absl::StatusCode::kFailedPrecondition);
  InteractionGoal turned = goals[0];
  turned.forward = -turned.forward;
  EXPECT_EQ(CheckGoal(chair, ObjectCategory::kChair, turned).code(),
            absl::StatusCode::kFailedPrecondition);
}

TEST_F(Cc0LibraryTest, HeldOutIdsAreSeatsAndBedsOfTheLibrary) {
  std::set<std::string_view> unique;
  std::map<ObjectCategory, int> held_per_category, total_per_category;
  for (const CatalogEntry& entry : catalog_->entries()) {
    const ObjectCategory category = CategoriseEntry(entry);
    if (scene::IsInteractable(category) && ExclusionReason(entry).empty()) {
      ++total_per_category[category];
    }
  }
  for (std::string_view id : HeldOutIds()) {
    EXPECT_TRUE(unique.insert(id).second) << "listed twice: " << id;
    const CatalogEntry& entry = EntryOf(id);
    EXPECT_TRUE(scene::IsInteractable(CategoriseEntry(entry))) << id;
    EXPECT_EQ(ExclusionReason(entry), "") << id;
    ++held_per_category[CategoriseEntry(entry)];
  }
  EXPECT_GE(held_per_category[ObjectCategory::kChair], 1);
  EXPECT_GE(held_per_category[ObjectCategory::kSofa], 1);
  EXPECT_GE(held_per_category[ObjectCategory::kBed], 1);
  // About one in five: never more than a third of a category, and the rest
  // stays for training.
  for (const auto& [category, held] : held_per_category) {
    EXPECT_LE(held * 3, total_per_category[category] + 1) << scene::CategoryName(category);
  }
}

TEST_F(Cc0LibraryTest, BuildsTheWholeLibraryAndListsWhatHasNoGoals) {
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<FurnitureLibrary> library = BuildFurnitureLibrary(*catalog_);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(library.ok()) << library.status();
  EXPECT_LT(seconds, 10.0);
  EXPECT_EQ(library->items.size() + library->excluded.size(), catalog_->entries().size());
  EXPECT_THAT(library->excluded, UnorderedElementsAre(HasSubstr("winchesterArmchair: CC-BY"),
                                                      HasSubstr("winchesterSofa: CC-BY")));
  EXPECT_EQ(library->Find("winchesterArmchair"), nullptr);
  EXPECT_EQ(library->Find("winchesterSofa"), nullptr);

  std::set<std::string> failed;
  int seats = 0;
  for (const FurnitureItem& item : library->items) {
    EXPECT_EQ(item.category == item.catalog_category, item.goal_failure.empty()) << item.short_id;
    if (!scene::IsInteractable(item.catalog_category)) {
      EXPECT_TRUE(item.goals.empty()) << item.short_id;
      EXPECT_FALSE(item.held_out) << item.short_id;
      continue;
    }
    ++seats;
    if (!item.goal_failure.empty()) {
      failed.insert(item.short_id);
      EXPECT_EQ(item.category, ObjectCategory::kObstacle);
      EXPECT_TRUE(item.goals.empty());
      continue;
    }
    EXPECT_FALSE(item.goals.empty()) << item.short_id;
    for (const InteractionGoal& goal : item.goals) {
      EXPECT_TRUE(CheckGoal(item.mesh, item.category, goal).ok()) << item.short_id;
      // The catalog's front is +Z: every seat with a back faces within 60
      // degrees of it, except on the arms of corner sofas.
      if (goal.action == GoalAction::kSit && goal.has_back &&
          item.category != ObjectCategory::kLShapedSofa) {
        EXPECT_GT(goal.forward.z(), 0.5f) << item.short_id;
      }
    }
  }
  EXPECT_EQ(seats, 30);
  // docs/furniture.md lists them with their heights.
  std::set<std::string> with_armrests, with_rungs;
  for (const FurnitureItem& item : library->items) {
    for (const InteractionGoal& goal : item.goals) {
      if (goal.armrest_height > 0) with_armrests.insert(item.short_id);
      if (goal.rung_height > 0) with_rungs.insert(item.short_id);
    }
  }
  EXPECT_THAT(with_armrests,
              UnorderedElementsAre("armchair", "armchair2", "modernArmchair", "designChair"));
  EXPECT_THAT(with_rungs, UnorderedElementsAre("stool", "stool2", "silla2"));
  // docs/furniture.md explains both: reclined, sloping seats.
  EXPECT_THAT(failed, UnorderedElementsAre("deckChair", "relaxChair"));
  for (std::string_view id : HeldOutIds()) {
    const FurnitureItem* item = library->Find(id);
    ASSERT_NE(item, nullptr) << id;
    EXPECT_TRUE(item->held_out) << id;
    EXPECT_FALSE(item->goals.empty()) << id << ": a held-out piece must have goals to test on";
  }
}

}  // namespace
}  // namespace samp::furniture
