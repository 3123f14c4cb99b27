// SampleInteractionGoals and Affords on the demo room with the shipped
// GoalNet: goals rest on the seat or mattress, never inside it, face the
// way the furniture is used, and errors name their field.
#include "core/motion/goals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/scene/mesh_import.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/motion/demo_world.h"
#include "tests/core/scene/test_meshes.h"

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

scene::ObjectInput Input(std::string id, scene::ObjectCategory category, scene::TriangleMesh mesh,
                         const geometry::Rigid& pose = geometry::Rigid::Identity()) {
  scene::ObjectInput in;
  in.id = std::move(id);
  in.category = category;
  in.local_mesh = std::move(mesh);
  in.pose = pose;
  return in;
}

// A 6 x 5 m room of hand-built box furniture (tests/core/scene/test_meshes.h),
// turned off the axes: a sofa with its back to the north wall, a bed with
// its headboard to the east wall, a chair and a backless stool in the open.
std::vector<scene::ObjectInput> BoxRoom() {
  using scene::BoxMesh;
  using scene::ObjectCategory;
  std::vector<scene::ObjectInput> room;
  room.push_back(
      Input("floor", ObjectCategory::kFloor, BoxMesh(Vec3(-3, -0.1f, -2.5f), Vec3(3, 0, 2.5f))));
  room.push_back(Input("wall_north", ObjectCategory::kWall,
                       BoxMesh(Vec3(-3, 0, -2.6f), Vec3(3, 2.6f, -2.5f))));
  room.push_back(Input("wall_east", ObjectCategory::kWall,
                       BoxMesh(Vec3(3, 0, -2.5f), Vec3(3.1f, 2.6f, 2.5f))));
  room.push_back(Input("sofa", ObjectCategory::kSofa, scene::testing::BoxSofa(),
                       geometry::YawTranslation(0.2f, Vec3(-1.2f, 0, -1.9f))));
  room.push_back(Input("bed", ObjectCategory::kBed, scene::testing::BoxBed(),
                       geometry::YawTranslation(-1.45f, Vec3(1.8f, 0, 0.6f))));
  room.push_back(Input("chair", ObjectCategory::kChair, scene::testing::BoxChair(),
                       geometry::YawTranslation(2.5f, Vec3(-1.5f, 0, 1.2f))));
  room.push_back(Input("stool", ObjectCategory::kStool, scene::testing::BoxStool(),
                       geometry::YawTranslation(0.6f, Vec3(0.0f, 0, 1.5f))));
  return room;
}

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

// How a client may send one piece of world geometry (as SetScene turns
// each into a scene::ObjectInput).
enum class Upload {
  kRotationInTransform,  // the mesh and its placement as the pose
  kRotationInVertices,   // the placed vertices, an identity pose
  kZUpFile,              // a Z-up file with up_axis Z
  kMirrored,             // mirrored in its local z, placed turned 180 degrees (the same
                         // world geometry for a piece symmetric in x)
};

void Reupload(Upload upload, scene::ObjectInput* object) {
  Eigen::Affine3f placement = Eigen::Affine3f::Identity();
  placement.matrix() = object->pose.matrix();
  switch (upload) {
    case Upload::kRotationInTransform:
      return;
    case Upload::kRotationInVertices:
      object->local_mesh = scene::Transformed(object->local_mesh, placement);
      object->pose = geometry::Rigid::Identity();
      return;
    case Upload::kZUpFile: {
      scene::MeshPlacement z_up;
      z_up.up_axis = geometry::UpAxis::kZ;
      const scene::TriangleMesh file =
          scene::Transformed(object->local_mesh, scene::LocalFromFile(z_up).inverse());
      object->local_mesh = scene::Transformed(file, scene::LocalFromFile(z_up));
      return;
    }
    case Upload::kMirrored: {
      Eigen::Affine3f mirror = Eigen::Affine3f::Identity();
      mirror.linear() = Vec3(1, 1, -1).asDiagonal();
      object->local_mesh = scene::Transformed(object->local_mesh, mirror);
      object->pose.rotate(Eigen::AngleAxisf(static_cast<float>(M_PI), Vec3::UnitY()));
      return;
    }
  }
}

float AngleBetween(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f));
}

struct Task {
  const char* id;
  Action action;
  uint64_t seed;
};

// The goals of `tasks` in a scene of `objects`, each of `reuploaded` sent
// the `upload` way.
std::vector<std::vector<InteractionGoal>> GoalsOf(std::vector<scene::ObjectInput> objects,
                                                  const std::vector<std::string>& reuploaded,
                                                  Upload upload, const std::vector<Task>& tasks,
                                                  const model::GoalNet& goal_net) {
  for (scene::ObjectInput& object : objects) {
    if (std::find(reuploaded.begin(), reuploaded.end(), object.id) != reuploaded.end()) {
      Reupload(upload, &object);
    }
  }
  auto scene = scene::Scene::Build(std::move(objects), {});
  EXPECT_TRUE(scene.ok()) << scene.status();
  std::vector<std::vector<InteractionGoal>> goals;
  if (!scene.ok()) return goals;
  for (const Task& task : tasks) {
    base::SeededRandom random(task.seed);
    auto sampled = SampleInteractionGoals(**scene, *(*scene)->FindObject(task.id), task.action, 8,
                                          goal_net, &random);
    EXPECT_TRUE(sampled.ok()) << task.id << ": " << sampled.status();
    goals.push_back(sampled.ok() ? *sampled : std::vector<InteractionGoal>{});
  }
  return goals;
}

// The largest position (m) and facing (rad) differences between two goal
// lists of `tasks`, which must be as long.
std::pair<float, float> Difference(const std::vector<std::vector<InteractionGoal>>& a,
                                   const std::vector<std::vector<InteractionGoal>>& b) {
  float position = 0.0f, facing = 0.0f;
  EXPECT_EQ(a.size(), b.size());
  for (size_t t = 0; t < a.size() && t < b.size(); ++t) {
    EXPECT_EQ(a[t].size(), b[t].size());
    for (size_t g = 0; g < a[t].size() && g < b[t].size(); ++g) {
      position = std::max(position, (a[t][g].position - b[t][g].position).norm());
      facing = std::max(facing, AngleBetween(a[t][g].forward, b[t][g].forward));
    }
  }
  return {position, facing};
}

constexpr float kDegree = static_cast<float>(M_PI / 180.0);

TEST_F(GoalsTest, TheDemoRoomsSeatsAndBedGetTheSameGoalsHoweverTheyAreUploaded) {
  absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
      furniture::Catalog::Open(std::string(furniture::kDefaultCc0Library));
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  absl::StatusOr<std::vector<furniture::PlacedObject>> room = furniture::BuildDemoRoom(**catalog);
  ASSERT_TRUE(room.ok()) << room.status();
  const std::vector<scene::ObjectInput> objects = furniture::ToObjectInputs(*room);
  const std::vector<std::string> pieces = {"sofa", "bed", "chair_1", "corner_sofa"};
  const std::vector<Task> tasks = {{"sofa", Action::kSit, 7},
                                   {"bed", Action::kLieDown, 3},
                                   {"chair_1", Action::kSit, 5},
                                   {"corner_sofa", Action::kSit, 9}};
  const auto reference =
      GoalsOf(objects, pieces, Upload::kRotationInTransform, tasks, *world_->goal_net);
  // Identical to the goals on the shared demo world (built the same way).
  for (size_t t = 0; t < tasks.size(); ++t) {
    base::SeededRandom random(tasks[t].seed);
    auto shared = SampleInteractionGoals(*world_->scene, Object(tasks[t].id), tasks[t].action, 8,
                                         *world_->goal_net, &random);
    ASSERT_TRUE(shared.ok());
    EXPECT_LT(Difference({*shared}, {reference[t]}).first, 1e-5f) << tasks[t].id;
  }
  // The catalog's pieces are not exactly symmetric, so no mirrored upload.
  for (Upload upload : {Upload::kRotationInVertices, Upload::kZUpFile}) {
    SCOPED_TRACE(static_cast<int>(upload));
    const auto [position, facing] =
        Difference(reference, GoalsOf(objects, pieces, upload, tasks, *world_->goal_net));
    EXPECT_LT(position, 0.01f);
    EXPECT_LT(facing, 2.0f * kDegree);
    std::printf("upload %d: goals differ by at most %.2g m and %.2g deg\n",
                static_cast<int>(upload), position, facing / kDegree);
  }
}

TEST_F(GoalsTest, BoxFurnitureGetsTheSameGoalsHoweverItIsUploaded) {
  const std::vector<scene::ObjectInput> objects = BoxRoom();
  // Not the backless stool: its four sides are alike, and the pose breaks
  // the tie (scene::FindObjectFrame), so a mirrored upload turns it.
  const std::vector<std::string> pieces = {"sofa", "bed", "chair"};
  const std::vector<Task> tasks = {{"sofa", Action::kSit, 7},
                                   {"sofa", Action::kLieDown, 8},
                                   {"bed", Action::kLieDown, 3},
                                   {"chair", Action::kSit, 5}};
  const auto reference =
      GoalsOf(objects, pieces, Upload::kRotationInTransform, tasks, *world_->goal_net);
  for (Upload upload : {Upload::kRotationInVertices, Upload::kZUpFile, Upload::kMirrored}) {
    SCOPED_TRACE(static_cast<int>(upload));
    const auto [position, facing] =
        Difference(reference, GoalsOf(objects, pieces, upload, tasks, *world_->goal_net));
    EXPECT_LT(position, 0.01f);
    EXPECT_LT(facing, 2.0f * kDegree);
    std::printf("upload %d: goals differ by at most %.2g m and %.2g deg\n",
                static_cast<int>(upload), position, facing / kDegree);
  }
}

// Every goal clears the geometry: outside every solid and 7 cm from every
// surface (the pelvis of a body resting on the seat, not in its cushions).
void ExpectClear(const scene::Scene& scene, const std::vector<InteractionGoal>& goals,
                 float* nearest) {
  for (const InteractionGoal& goal : goals) {
    EXPECT_EQ(scene.PenetrationDepth(goal.position), 0.0f) << goal.position.transpose();
    const float distance = scene.SurfaceDistance(goal.position);
    EXPECT_GE(distance, 0.07f - 1e-4f) << goal.position.transpose();
    *nearest = std::min(*nearest, distance);
  }
}

TEST_F(GoalsTest, EveryGoalOnTheDemoRoomClearsTheGeometry) {
  float nearest = geometry::kInfinity;
  int checked = 0;
  for (const scene::SceneObject& object : world_->scene->objects()) {
    for (Action action : {Action::kSit, Action::kLieDown}) {
      if (!Affords(object.category, action)) continue;
      for (uint64_t seed = 1; seed <= 4; ++seed) {
        SCOPED_TRACE(object.id + " seed " + std::to_string(seed));
        base::SeededRandom random(seed);
        auto goals =
            SampleInteractionGoals(*world_->scene, object, action, 8, *world_->goal_net, &random);
        ASSERT_TRUE(goals.ok()) << goals.status();
        ExpectClear(*world_->scene, *goals, &nearest);
        checked += static_cast<int>(goals->size());
      }
    }
  }
  std::printf("%d goals, nearest surface %.3f m\n", checked, nearest);
}

TEST_F(GoalsTest, EveryGoalOnBoxFurnitureClearsTheGeometry) {
  auto scene = scene::Scene::Build(BoxRoom(), {});
  ASSERT_TRUE(scene.ok()) << scene.status();
  float nearest = geometry::kInfinity;
  for (const scene::SceneObject& object : (*scene)->objects()) {
    for (Action action : {Action::kSit, Action::kLieDown}) {
      if (!Affords(object.category, action)) continue;
      for (uint64_t seed = 1; seed <= 4; ++seed) {
        SCOPED_TRACE(object.id + " seed " + std::to_string(seed));
        base::SeededRandom random(seed);
        auto goals = SampleInteractionGoals(**scene, object, action, 8, *world_->goal_net, &random);
        ASSERT_TRUE(goals.ok()) << goals.status();
        ExpectClear(**scene, *goals, &nearest);
      }
    }
  }
  std::printf("nearest surface %.3f m\n", nearest);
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
