// SampleInteractionGoals and Affords on the demo room with the shipped
// GoalNet: goals rest on the seat or mattress, never inside it, face the
// way the furniture is used, and errors name their field.
#include "core/motion/goals.h"

#include <cmath>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/motion/demo_world.h"

namespace samp::motion {
namespace {

using clip::Action;
using scene::ObjectCategory;
using ::testing::HasSubstr;

TEST(AffordsTest, MatchesWhatTheStudiosDataHolds) {
  for (ObjectCategory seat :
       {ObjectCategory::kChair, ObjectCategory::kArmchair, ObjectCategory::kStool,
        ObjectCategory::kBench, ObjectCategory::kSofa, ObjectCategory::kLShapedSofa}) {
    EXPECT_TRUE(Affords(seat, Action::kSit)) << scene::CategoryName(seat);
  }
  EXPECT_TRUE(Affords(ObjectCategory::kBed, Action::kLieDown));
  EXPECT_TRUE(Affords(ObjectCategory::kSofa, Action::kLieDown));
  EXPECT_TRUE(Affords(ObjectCategory::kLShapedSofa, Action::kLieDown));
  // Beds carry only lie goals in the data; chairs are never lain on.
  EXPECT_FALSE(Affords(ObjectCategory::kBed, Action::kSit));
  EXPECT_FALSE(Affords(ObjectCategory::kChair, Action::kLieDown));
  for (ObjectCategory other : {ObjectCategory::kFloor, ObjectCategory::kWall,
                               ObjectCategory::kObstacle, ObjectCategory::kTable}) {
    EXPECT_FALSE(Affords(other, Action::kSit));
    EXPECT_FALSE(Affords(other, Action::kLieDown));
  }
  EXPECT_FALSE(Affords(ObjectCategory::kSofa, Action::kWalk));
}

class GoalsTest : public testing::DemoWorldTest {
 protected:
  const scene::SceneObject& Object(const char* id) { return *world_->scene->FindObject(id); }
};

// Every goal lies over the object, on its surface (the pelvis a hand above
// it, not inside it), with a horizontal unit forward.
void ExpectOnSurface(const scene::Scene& scene, const scene::SceneObject& object,
                     const std::vector<InteractionGoal>& goals) {
  const geometry::Aabb reach = object.world_bounds.Padded(0.2f);
  for (size_t g = 0; g < goals.size(); ++g) {
    SCOPED_TRACE(g);
    const InteractionGoal& goal = goals[g];
    EXPECT_TRUE(reach.Contains(goal.position)) << goal.position.transpose();
    EXPECT_EQ(scene.PenetrationDepth(goal.position), 0.0f);
    // The pelvis rests about 0.1 m above the seat: geometry within 0.25 m.
    EXPECT_LT(scene.SurfaceDistance(goal.position), 0.25f);
    EXPECT_GT(goal.position.y(), object.world_bounds.min.y() + 0.2f);
    EXPECT_NEAR(goal.forward.norm(), 1.0f, 1e-5f);
    EXPECT_NEAR(goal.forward.y(), 0.0f, 1e-6f);
  }
}

TEST_F(GoalsTest, SofaSitGoalsRestOnTheSeatFacingTheRoom) {
  base::SeededRandom random(7);
  auto goals = SampleInteractionGoals(*world_->scene, Object("sofa"), Action::kSit, 8,
                                      *world_->goal_net, &random);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 8u);
  ExpectOnSurface(*world_->scene, Object("sofa"), *goals);
  // The sofa stands against the south wall (+z): sitting faces -z.
  for (const InteractionGoal& goal : *goals) EXPECT_LT(goal.forward.z(), -0.8f);
}

TEST_F(GoalsTest, BedLieGoalsRestOnTheMattressAlongTheBed) {
  base::SeededRandom random(3);
  auto goals = SampleInteractionGoals(*world_->scene, Object("bed"), Action::kLieDown, 8,
                                      *world_->goal_net, &random);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ExpectOnSurface(*world_->scene, Object("bed"), *goals);
  const geometry::Aabb& bed = Object("bed").world_bounds;
  for (const InteractionGoal& goal : *goals) {
    // On the mattress, not at its edge, the head toward one of the ends
    // of the bed's long (x) axis.
    EXPECT_GT(goal.position.x(), bed.min.x() + 0.3f);
    EXPECT_LT(goal.position.x(), bed.max.x() - 0.3f);
    EXPECT_GT(std::fabs(goal.forward.x()), 0.9f);
  }
}

TEST_F(GoalsTest, SameSeedGivesTheSameGoalsAndOthersDiffer) {
  base::SeededRandom a(11), b(11), c(12);
  const auto& sofa = Object("sofa");
  auto ga = SampleInteractionGoals(*world_->scene, sofa, Action::kSit, 4, *world_->goal_net, &a);
  auto gb = SampleInteractionGoals(*world_->scene, sofa, Action::kSit, 4, *world_->goal_net, &b);
  auto gc = SampleInteractionGoals(*world_->scene, sofa, Action::kSit, 4, *world_->goal_net, &c);
  ASSERT_TRUE(ga.ok() && gb.ok() && gc.ok());
  float difference = 0.0f;
  for (size_t g = 0; g < 4; ++g) {
    EXPECT_EQ((*ga)[g].position, (*gb)[g].position);
    EXPECT_EQ((*ga)[g].forward, (*gb)[g].forward);
    difference += ((*ga)[g].position - (*gc)[g].position).norm();
  }
  EXPECT_GT(difference, 1e-3f);
}

TEST_F(GoalsTest, ErrorsNameTheirField) {
  base::SeededRandom random(1);
  auto bed_sit = SampleInteractionGoals(*world_->scene, Object("bed"), Action::kSit, 1,
                                        *world_->goal_net, &random);
  ASSERT_FALSE(bed_sit.ok());
  EXPECT_EQ(bed_sit.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bed_sit.status().message(), HasSubstr("action"));
  auto table = SampleInteractionGoals(*world_->scene, Object("dining_table"), Action::kSit, 1,
                                      *world_->goal_net, &random);
  ASSERT_FALSE(table.ok());
  EXPECT_THAT(table.status().message(), HasSubstr("action"));
  for (int count : {0, -1, model::GoalNetLimits::kMaxGoals + 1}) {
    auto bad = SampleInteractionGoals(*world_->scene, Object("sofa"), Action::kSit, count,
                                      *world_->goal_net, &random);
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(bad.status().message(), HasSubstr("count"));
  }
}

}  // namespace
}  // namespace samp::motion
