// Character on the demo room with the shipped models: creation and command
// errors, continuity, batching, and the tasks of issue 7 (sit on the sofa,
// lie on the bed, an unreachable target fails).
#include "core/motion/character.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/motion/batch.h"
#include "core/scene/mesh.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/motion/demo_world.h"

namespace samp::motion {
namespace {

using clip::Action;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr int kFramesPerSecond = 30;

class CharacterTest : public testing::DemoWorldTest {
 protected:
  std::unique_ptr<Character> Make(const Vec3& start, float heading_deg, uint64_t seed) {
    CharacterOptions options;
    options.start_position = start;
    options.start_heading = heading_deg * static_cast<float>(M_PI) / 180.0f;
    options.seed = seed;
    auto c = Character::Create(world_, options);
    EXPECT_TRUE(c.ok()) << c.status();
    return c.ok() ? *std::move(c) : nullptr;
  }

  // Steps until the task leaves kRunning or `seconds` pass; returns the
  // frames stepped.
  std::vector<CharacterFrame> Run(Character* c, double seconds) {
    std::vector<CharacterFrame> frames;
    const int n = static_cast<int>(seconds * kFramesPerSecond);
    for (int f = 0; f < n; ++f) {
      auto frame = c->Step(&scratch_);
      EXPECT_TRUE(frame.ok()) << frame.status();
      if (!frame.ok()) break;
      frames.push_back(*frame);
      if (c->task().state != TaskState::kRunning && c->task().state != TaskState::kNone) break;
    }
    return frames;
  }

  static Command Interact(const char* object, Action action, double budget = 30.0) {
    Command c;
    c.kind = InteractCommand{object, action, std::nullopt, {}};
    c.time_budget_s = budget;
    return c;
  }

  model::MotionNetScratch scratch_;
};

bool Finite(const CharacterFrame& f) {
  for (const Vec3& p : f.global_positions) {
    if (!p.allFinite()) return false;
  }
  return f.root.matrix().allFinite();
}

float Horizontal(const Vec3& a, const Vec3& b) { return std::hypot(a.x() - b.x(), a.z() - b.z()); }

TEST_F(CharacterTest, StartsStandingIdleAndStaysNearItsStart) {
  auto c = Make(Vec3(0, 0, 0), 0.0f, 1);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->phase(), Phase::kIdle);
  EXPECT_EQ(c->task().state, TaskState::kNone);
  EXPECT_EQ(c->time(), 0.0);
  const Vec3 start = c->current().root.translation();
  EXPECT_NEAR(c->current().global_positions[0].y(), 0.95f, 0.05f);
  for (int f = 0; f < 3 * kFramesPerSecond; ++f) {
    auto frame = c->Step(&scratch_);
    ASSERT_TRUE(frame.ok()) << frame.status();
    ASSERT_TRUE(Finite(*frame));
    EXPECT_NEAR(frame->time, (f + 1) * kFrameSeconds, 1e-9);
  }
  EXPECT_LT(Horizontal(c->current().root.translation(), start), 0.5f);
  EXPECT_NEAR(c->current().root.translation().y(), 0.0f, 1e-4f);  // on the floor
  EXPECT_GT(c->current().global_positions[0].y(), 0.75f);         // still standing
}

TEST_F(CharacterTest, CreateRefusesBadOptionsNamingTheField) {
  struct Case {
    const char* field;
    CharacterOptions options;
  };
  std::vector<Case> cases(6);
  cases[0] = {"start_position", {}};
  cases[0].options.start_position = Vec3(std::nanf(""), 0, 0);
  cases[1] = {"start_position", {}};
  cases[1].options.start_position = Vec3(40, 0, 0);  // outside the room
  cases[2] = {"start_heading", {}};
  cases[2].options.start_heading = INFINITY;
  cases[3] = {"latent_sigma", {}};
  cases[3].options.latent_sigma = -1.0f;
  cases[4] = {"arrive_tolerance_m", {}};
  cases[4].options.arrive_tolerance_m = 0.0f;
  cases[5] = {"reached_action_weight", {}};
  cases[5].options.reached_action_weight = 1.5f;
  for (const Case& c : cases) {
    auto created = Character::Create(world_, c.options);
    ASSERT_FALSE(created.ok()) << c.field;
    EXPECT_EQ(created.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(created.status().message(), HasSubstr(c.field));
  }
  auto partial = std::make_shared<World>(*world_);
  partial->goal_net = nullptr;
  auto missing = Character::Create(partial, CharacterOptions{});
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(CharacterTest, BadCommandsNameTheirFieldAndLeaveTheRunningCommand) {
  auto c = Make(Vec3(0, 0, 0), 0.0f, 2);
  ASSERT_NE(c, nullptr);
  Command walk;
  walk.kind = LocomoteCommand{Vec3(1, 0, 0), 0.0f, false};
  ASSERT_TRUE(c->SetCommand(walk).ok());
  Run(c.get(), 2.0);  // turns toward +x, then walks
  ASSERT_EQ(c->phase(), Phase::kLocomoting);

  struct Case {
    const char* field;
    absl::StatusCode code;
    Command command;
  };
  std::vector<Case> cases;
  auto add = [&](const char* field, absl::StatusCode code, Command command) {
    cases.push_back({field, code, std::move(command)});
  };
  Command cmd;
  cmd.kind = LocomoteCommand{Vec3(0, 1, 0), 0.0f, false};  // straight up
  add("locomote.direction", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind = LocomoteCommand{Vec3(1, 0, 0), 7.0f, false};
  add("locomote.speed", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind = GoToCommand{Vec3(std::nanf(""), 0, 0), false};
  add("go_to.target", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind = GoToCommand{Vec3(50, 0, 0), false};
  add("go_to.target", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind = InteractCommand{"no_such_sofa", Action::kSit, std::nullopt, {}};
  add("interact.object_id", absl::StatusCode::kNotFound, cmd);
  cmd.kind = InteractCommand{"bed", Action::kSit, std::nullopt, {}};
  add("interact.action", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind = InteractCommand{"sofa", Action::kWalk, std::nullopt, {}};
  add("interact.action", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind = InteractCommand{"bookcase", Action::kSit, std::nullopt, {}};
  add("interact.action", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind =
      InteractCommand{"sofa", Action::kSit, InteractionGoal{Vec3(0, 0.5f, 0), Vec3::UnitZ()}, {}};
  add("interact.goal.position", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind = InteractCommand{
      "sofa", Action::kSit, InteractionGoal{Vec3(-2, 0.55f, 2.6f), Vec3(0, 0, 0)}, {}};
  add("interact.goal.forward", absl::StatusCode::kInvalidArgument, cmd);
  cmd.kind = IdleCommand{};
  cmd.time_budget_s = 0.0;
  add("time_budget", absl::StatusCode::kInvalidArgument, cmd);
  cmd.time_budget_s = kMaxTaskBudgetSeconds * 2;
  add("time_budget", absl::StatusCode::kInvalidArgument, cmd);

  const TaskStatus before = c->task();
  for (const Case& k : cases) {
    auto plan = c->SetCommand(k.command);
    ASSERT_FALSE(plan.ok()) << k.field;
    EXPECT_EQ(plan.status().code(), k.code) << k.field;
    EXPECT_THAT(plan.status().message(), HasSubstr(k.field));
    EXPECT_EQ(c->task().state, before.state);
    EXPECT_EQ(c->task().started_at, before.started_at);
  }
  // Still walking toward +x.
  const Vec3 from = c->current().root.translation();
  Run(c.get(), 2.0);
  EXPECT_EQ(c->phase(), Phase::kLocomoting);
  EXPECT_GT(c->current().root.translation().x() - from.x(), 1.0f);
}

TEST_F(CharacterTest, ReplacingACommandMidMotionKeepsTheMotionContinuous) {
  auto c = Make(Vec3(-0.5f, 0, -0.5f), 0.0f, 3);
  ASSERT_NE(c, nullptr);
  Command walk;
  walk.kind = LocomoteCommand{Vec3(1, 0, 1), 0.0f, false};
  ASSERT_TRUE(c->SetCommand(walk).ok());
  std::vector<CharacterFrame> frames = Run(c.get(), 2.0);
  Command go;
  go.kind = GoToCommand{Vec3(-1.5f, 0, 0.5f), false};
  ASSERT_TRUE(c->SetCommand(go).ok());
  for (const CharacterFrame& f : Run(c.get(), 1.5)) frames.push_back(f);
  Command idle;
  idle.kind = IdleCommand{};
  ASSERT_TRUE(c->SetCommand(idle).ok());
  for (const CharacterFrame& f : Run(c.get(), 1.5)) frames.push_back(f);
  ASSERT_EQ(frames.size(), 150u);
  for (size_t f = 1; f < frames.size(); ++f) {
    SCOPED_TRACE(f);
    // A walk covers about 4 cm per frame; a jump would be far more.
    EXPECT_LT((frames[f].root.translation() - frames[f - 1].root.translation()).norm(), 0.08f);
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      EXPECT_LT((frames[f].global_positions[j] - frames[f - 1].global_positions[j]).norm(), 0.15f);
    }
  }
}

TEST_F(CharacterTest, AloneEqualsInsideABatchOf200Others) {
  auto alone = Make(Vec3(0, 0, 0), 0.0f, 42);
  auto twin = Make(Vec3(0, 0, 0), 0.0f, 42);
  ASSERT_NE(alone, nullptr);
  ASSERT_NE(twin, nullptr);
  ASSERT_TRUE(alone->SetCommand(Interact("sofa", Action::kSit)).ok());
  ASSERT_TRUE(twin->SetCommand(Interact("sofa", Action::kSit)).ok());
  std::vector<std::unique_ptr<Character>> others;
  std::vector<Character*> batch;
  for (int b = 0; b < 200; ++b) {
    others.push_back(Make(Vec3(-2.0f + 0.02f * b, 0, -0.5f + 0.005f * b), 1.8f * b, 1000 + b));
    ASSERT_NE(others.back(), nullptr);
    Command cmd;
    if (b % 3 == 0) cmd.kind = LocomoteCommand{Vec3(std::sin(0.1f * b), 0, std::cos(0.1f * b))};
    if (b % 3 == 1) cmd.kind = InteractCommand{"bed", Action::kLieDown, std::nullopt, {}};
    ASSERT_TRUE(others.back()->SetCommand(cmd).ok());
    batch.push_back(others.back().get());
    if (b == 117) batch.push_back(twin.get());
  }
  BatchStepper stepper;
  model::ThreadTeam team(2);
  std::vector<CharacterFrame> frames;
  for (int f = 0; f < 45; ++f) {
    auto solo = alone->Step(&scratch_);
    ASSERT_TRUE(solo.ok());
    ASSERT_TRUE(stepper.Step(batch, f % 2 == 0 ? &team : nullptr, &frames).ok());
    const CharacterFrame& in_batch = frames[118];
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      ASSERT_LT((solo->global_positions[j] - in_batch.global_positions[j]).norm(), 1e-5f)
          << "frame " << f << " joint " << j;
    }
    ASSERT_LT((solo->root.matrix() - in_batch.root.matrix()).norm(), 1e-5f);
    ASSERT_EQ(solo->phase, in_batch.phase);
  }
}

TEST_F(CharacterTest, BatchRefusesCharactersOfAnotherNetwork) {
  auto a = Make(Vec3(0, 0, 0), 0.0f, 1);
  auto other_world = std::make_shared<World>(*world_);
  auto net = model::MotionNet::Random(world_->motion_net->architecture(), 5);
  ASSERT_TRUE(net.ok());
  other_world->motion_net = *std::move(net);
  CharacterOptions options;
  auto b = Character::Create(other_world, options);
  ASSERT_TRUE(b.ok());
  BatchStepper stepper;
  std::vector<CharacterFrame> frames;
  std::vector<Character*> both = {a.get(), b->get()};
  const absl::Status s = stepper.Step(both, nullptr, &frames);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("characters[1]"));
  // Nothing was stepped: both can still step alone.
  EXPECT_TRUE(a->Step(&scratch_).ok());
}

// The acceptance task, on a few of samp-motion-eval's starts.
TEST_F(CharacterTest, SitsOnTheSofaWithin30Seconds) {
  struct Start {
    Vec3 position;
    float heading;
    uint64_t seed;
  };
  for (const Start& s : {Start{Vec3(0, 0, 0), 0.0f, 1}, Start{Vec3(-2.0f, 0, 0.2f), 45.0f, 5},
                         Start{Vec3(0.3f, 0, 2.0f), 200.0f, 8}}) {
    SCOPED_TRACE(s.seed);
    auto c = Make(s.position, s.heading, s.seed);
    ASSERT_NE(c, nullptr);
    auto plan = c->SetCommand(Interact("sofa", Action::kSit));
    ASSERT_TRUE(plan.ok()) << plan.status();
    ASSERT_TRUE(plan->goal.has_value());
    EXPECT_GE(plan->waypoints.size(), 2u);
    EXPECT_FALSE(plan->partial);
    bool saw_navigating = false, saw_sitting = false;
    for (const CharacterFrame& f : Run(c.get(), 30.0)) {
      saw_navigating |= f.phase == Phase::kNavigating;
      saw_sitting |= f.phase == Phase::kSittingDown;
    }
    ASSERT_EQ(c->task().state, TaskState::kReached) << c->task().detail;
    EXPECT_EQ(c->phase(), Phase::kSeated);
    EXPECT_TRUE(saw_navigating);
    EXPECT_TRUE(saw_sitting);
    const CharacterFrame& now = c->current();
    EXPECT_LT((now.global_positions[0] - plan->goal->position).norm(), 0.2f);
    EXPECT_GT(now.actions[static_cast<int>(Action::kSit)], 0.75f);
  }
}

// Standing up from `c`'s seat or bed within `seconds`: reached, standing
// idle, the pelvis at standing height.
void ExpectStandsUp(Character* c, model::MotionNetScratch* scratch, double seconds) {
  Command up;
  up.kind = StandUpCommand{};
  up.time_budget_s = seconds;
  ASSERT_TRUE(c->SetCommand(up).ok());
  EXPECT_EQ(c->task().state, TaskState::kRunning);
  bool saw_standing_up = false;
  for (int f = 0; f < seconds * kFramesPerSecond && c->task().state == TaskState::kRunning; ++f) {
    ASSERT_TRUE(c->Step(scratch).ok());
    saw_standing_up |= c->phase() == Phase::kStandingUp;
  }
  ASSERT_EQ(c->task().state, TaskState::kReached) << c->task().detail;
  EXPECT_TRUE(saw_standing_up);
  EXPECT_EQ(c->phase(), Phase::kIdle);
  EXPECT_GT(c->current().global_positions[0].y(), 0.8f);
}

// Lying is less sure than sitting (docs/quality.md: 37 of 40 on other
// seeds), and a build with other rounding (a debug or sanitizer build)
// takes other paths through the chaotic rollout: two of three starts must
// lie, and the first that does gets up again.
TEST_F(CharacterTest, LiesOnTheBedAndGetsUpAgain) {
  struct Start {
    Vec3 position;
    float heading;
    uint64_t seed;
  };
  int lying = 0;
  std::unique_ptr<Character> first;
  for (const Start& s : {Start{Vec3(0, 0, 0), 0.0f, 1}, Start{Vec3(1.0f, 0, 0.6f), 90.0f, 2},
                         Start{Vec3(-2.0f, 0, 0.2f), 45.0f, 5}}) {
    auto c = Make(s.position, s.heading, s.seed);
    ASSERT_NE(c, nullptr);
    auto plan = c->SetCommand(Interact("bed", Action::kLieDown));
    ASSERT_TRUE(plan.ok()) << plan.status();
    Run(c.get(), 30.0);
    if (c->task().state != TaskState::kReached) continue;
    ++lying;
    EXPECT_EQ(c->phase(), Phase::kLying);
    EXPECT_GT(c->current().actions[static_cast<int>(Action::kLieDown)], 0.75f);
    if (first == nullptr) first = std::move(c);
  }
  EXPECT_GE(lying, 2);
  ASSERT_NE(first, nullptr);
  ExpectStandsUp(first.get(), &scratch_, 10.0);
}

TEST_F(CharacterTest, StandsUpFromTheSofa) {
  auto c = Make(Vec3(0.3f, 0, 2.0f), 200.0f, 8);
  ASSERT_NE(c, nullptr);
  ASSERT_TRUE(c->SetCommand(Interact("sofa", Action::kSit)).ok());
  Run(c.get(), 30.0);
  ASSERT_EQ(c->task().state, TaskState::kReached);
  ExpectStandsUp(c.get(), &scratch_, 10.0);
}

TEST_F(CharacterTest, TimeBudgetFailsWithTheDistanceLeft) {
  auto c = Make(Vec3(3.0f, 0, 0.3f), 270.0f, 9);
  ASSERT_TRUE(c->SetCommand(Interact("sofa", Action::kSit, 2.0)).ok());
  const std::vector<CharacterFrame> frames = Run(c.get(), 5.0);
  ASSERT_EQ(c->task().state, TaskState::kFailed);
  EXPECT_THAT(c->task().detail, HasSubstr("time budget of 2 s exhausted"));
  EXPECT_THAT(c->task().detail, HasSubstr("m from the goal (navigating"));
  EXPECT_THAT(c->task().detail, Not(HasSubstr("inf")));
  EXPECT_NEAR(frames.size(), 2 * kFramesPerSecond + 1, 1);
}

// ---------------------------------------------------------------------------
// Motion that respects the world (issue 15).

float TorsoTiltDeg(const CharacterFrame& f) {
  const Vec3 up =
      f.global_positions[skeleton::Index(skeleton::Joint::kNeck)] - f.global_positions[0];
  return std::acos(std::clamp(up.y() / up.norm(), -1.0f, 1.0f)) * 180.0f / static_cast<float>(M_PI);
}

float RootOffFloor(const World& world, const CharacterFrame& f) {
  auto near = world.navmesh->NearestNavigable(f.root.translation());
  return near.ok() ? Horizontal(*near, f.root.translation()) : 99.0f;
}

// Every streamed frame: the foot joints no more than 1 cm under the floor
// or inside furniture, no joint inside a wall, and the phase consistent
// with the pose (character.h, Phase).
void ExpectFramesRespectTheWorld(const World& world, const std::vector<CharacterFrame>& frames) {
  using skeleton::Joint;
  int below = 0, in_furniture = 0, in_wall = 0, inconsistent = 0;
  for (const CharacterFrame& f : frames) {
    for (Joint j : {Joint::kLeftAnkle, Joint::kLeftFoot, Joint::kRightAnkle, Joint::kRightFoot}) {
      const Vec3& p = f.global_positions[skeleton::Index(j)];
      if (p.y() < world.floor->HeightAt(p.x(), p.z()) - 0.01f) ++below;
      if (world.scene->PenetrationDepth(p) > 0.01f) ++in_furniture;
    }
    for (const Vec3& p : f.global_positions) in_wall += InsideAWall(*world.scene, p);
    const float tilt = TorsoTiltDeg(f);
    switch (f.phase) {
      case Phase::kIdle:
      case Phase::kLocomoting:
      case Phase::kNavigating:
      case Phase::kApproaching:
      case Phase::kStandingUp:
        if (tilt >= 45.0f) ++inconsistent;
        break;
      case Phase::kSeated:
        if (tilt >= 45.0f || f.global_positions[0].y() > 0.8f) ++inconsistent;
        break;
      default:
        break;
    }
  }
  EXPECT_EQ(below, 0) << "foot joints more than 1 cm under the floor";
  EXPECT_EQ(in_furniture, 0) << "foot joints more than 1 cm inside furniture";
  EXPECT_EQ(in_wall, 0) << "joints inside a wall";
  EXPECT_EQ(inconsistent, 0) << "frames whose phase says upright or seated while the torso lies";
}

TEST_F(CharacterTest, LocomotingIntoAWallSlidesAlongItOnTheFloor) {
  auto c = Make(Vec3(0, 0, 0), 90.0f, 3);  // facing +X, the east wall at x = 4
  ASSERT_NE(c, nullptr);
  Command east;
  east.kind = LocomoteCommand{Vec3::UnitX(), 0.0f, false};
  ASSERT_TRUE(c->SetCommand(east).ok());
  float worst = 0.0f, east_most = -10.0f;
  std::vector<CharacterFrame> frames;
  for (int f = 0; f < 10 * kFramesPerSecond; ++f) {
    auto frame = c->Step(&scratch_);
    ASSERT_TRUE(frame.ok());
    frames.push_back(*frame);
    worst = std::max(worst, RootOffFloor(*world_, *frame));
    for (const Vec3& p : frame->global_positions) east_most = std::max(east_most, p.x());
  }
  EXPECT_LT(worst, 0.05f) << "the root left the navigable floor";
  EXPECT_LT(east_most, 4.0f) << "a joint went through the east wall";
  EXPECT_GT(c->current().root.translation().x(), 2.5f) << "it should still walk east";
  ExpectFramesRespectTheWorld(*world_, frames);
}

TEST_F(CharacterTest, AStartInsideTheBedStandsOnTheNearestFloor) {
  const scene::SceneObject* bed = world_->scene->FindObject("bed");
  ASSERT_NE(bed, nullptr);
  const Vec3 centre = bed->world_bounds.Centre();
  // Just inside the bed's edge, so that the floor beside it is within 1 m.
  const Vec3 inside(centre.x(), 0.0f, bed->world_bounds.max.z() - 0.2f);
  auto c = Make(inside, 0.0f, 1);
  ASSERT_NE(c, nullptr);
  EXPECT_LT(RootOffFloor(*world_, c->current()), 0.03f);
  EXPECT_LT(Horizontal(c->current().root.translation(), inside), kMaxStartSnap);
  EXPECT_EQ(world_->scene->PenetrationDepth(c->current().global_positions[0]), 0.0f);
  // Deep inside (more than 1 m from any navigable floor): refused.
  const geometry::Aabb& b = bed->world_bounds;
  if (b.Size().x() > 2.3f && b.Size().z() > 2.3f) {
    CharacterOptions deep;
    deep.start_position = centre;
    auto refused = Character::Create(world_, deep);
    EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  }
}

TEST(CharacterStartTest, AStartFarFromAnyNavigableFloorIsRefusedNamingIt) {
  std::vector<scene::ObjectInput> objects;
  scene::ObjectInput floor;
  floor.id = "floor";
  floor.category = scene::ObjectCategory::kFloor;
  floor.local_mesh = scene::BoxMesh(Vec3(-4, -0.1f, -4), Vec3(4, 0, 4));
  objects.push_back(floor);
  scene::ObjectInput block;
  block.id = "block";
  block.category = scene::ObjectCategory::kObstacle;
  block.local_mesh = scene::BoxMesh(Vec3(-1.5f, 0, -1.5f), Vec3(1.5f, 1.0f, 1.5f));
  objects.push_back(block);
  auto world = testing::WorldOf(std::move(objects));
  if (!world.ok() && world.status().code() == absl::StatusCode::kNotFound) {
    GTEST_SKIP() << world.status();
  }
  ASSERT_TRUE(world.ok()) << world.status();
  CharacterOptions options;
  options.start_position = Vec3(0, 0, 0);
  auto refused = Character::Create(*world, options);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.status().message(), HasSubstr("start_position"));
  options.start_position = Vec3(1.2f, 0, 0);  // 0.6 m from the floor beside the block
  auto snapped = Character::Create(*world, options);
  ASSERT_TRUE(snapped.ok()) << snapped.status();
  EXPECT_GE((*snapped)->current().root.translation().x(), 1.5f);
}

// Sitting: reached means on the goal (ReachTolerances' defaults), and
// standing up ends beside the sofa, both feet down, on the navigable floor.
TEST_F(CharacterTest, ASitIsReachedOnTheGoalAndStandingUpEndsBesideTheSofa) {
  auto c = Make(Vec3(0.3f, 0, 2.0f), 200.0f, 8);
  ASSERT_NE(c, nullptr);
  auto plan = c->SetCommand(Interact("sofa", Action::kSit));
  ASSERT_TRUE(plan.ok() && plan->goal.has_value());
  std::vector<CharacterFrame> frames = Run(c.get(), 30.0);
  ASSERT_EQ(c->task().state, TaskState::kReached) << c->task().detail;
  const CharacterFrame& seated = c->current();
  EXPECT_LE(Horizontal(seated.global_positions[0], plan->goal->position), 0.08f);
  const Vec3 facing = seated.root.linear() * Vec3::UnitZ();
  EXPECT_GT(facing.dot(plan->goal->forward), std::cos(15.0f * static_cast<float>(M_PI) / 180.0f));
  EXPECT_GT(seated.contacts[static_cast<int>(clip::ContactPoint::kPelvis)], 0.5f);
  ExpectStandsUp(c.get(), &scratch_, 10.0);
  const CharacterFrame& up = c->current();
  EXPECT_LT(RootOffFloor(*world_, up), 0.03f);
  for (const Vec3& p : up.global_positions) {
    EXPECT_LE(world_->scene->PenetrationDepth(p), 0.03f);
  }
  for (skeleton::Joint ankle : {skeleton::Joint::kLeftAnkle, skeleton::Joint::kRightAnkle}) {
    EXPECT_LT(up.global_positions[skeleton::Index(ankle)].y(),
              c->skeleton().ankle_height() + 0.03f);
  }
  ExpectFramesRespectTheWorld(*world_, frames);
}

TEST_F(CharacterTest, LyingAndGettingUpKeepThePhaseTrueToTheBody) {
  auto c = Make(Vec3(1.0f, 0, 0.6f), 90.0f, 2);
  ASSERT_NE(c, nullptr);
  ASSERT_TRUE(c->SetCommand(Interact("bed", Action::kLieDown)).ok());
  std::vector<CharacterFrame> frames = Run(c.get(), 30.0);
  Command up;
  up.kind = StandUpCommand{};
  up.time_budget_s = 15.0;
  ASSERT_TRUE(c->SetCommand(up).ok());
  for (const CharacterFrame& f : Run(c.get(), 15.0)) frames.push_back(f);
  ExpectFramesRespectTheWorld(*world_, frames);
  for (const CharacterFrame& f : frames) {
    const Vec3& pelvis = f.global_positions[0];
    // The bed is against the walls: no joint leaves the room.
    ASSERT_LT(std::fabs(pelvis.x()), 4.0f);
    ASSERT_LT(RootOffFloor(*world_, f), 2.0f);
  }
}

// A goal the body cannot take (facing into the backrest): the sit makes no
// progress and fails with what blocks it, long before its budget.
TEST_F(CharacterTest, ATaskThatMakesNoProgressFailsWithTheReason) {
  auto c = Make(Vec3(0.3f, 0, 2.0f), 200.0f, 8);
  ASSERT_NE(c, nullptr);
  auto sampled = c->SetCommand(Interact("sofa", Action::kSit));
  ASSERT_TRUE(sampled.ok() && sampled->goal.has_value());
  Command backwards = Interact("sofa", Action::kSit, 60.0);
  InteractionGoal goal = *sampled->goal;
  goal.forward = -goal.forward;
  std::get<InteractCommand>(backwards.kind).goal = goal;
  ASSERT_TRUE(c->SetCommand(backwards).ok());
  Run(c.get(), 60.0);
  ASSERT_EQ(c->task().state, TaskState::kFailed);
  EXPECT_THAT(c->task().detail, HasSubstr("no progress for 5 s"));
  EXPECT_THAT(c->task().detail, HasSubstr("from the goal"));
  EXPECT_LT(c->time(), 45.0);
}

TEST_F(CharacterTest, ReachTolerancesOutOfRangeNameTheField) {
  auto c = Make(Vec3(0, 0, 0), 0.0f, 1);
  ASSERT_NE(c, nullptr);
  Command cmd = Interact("sofa", Action::kSit);
  std::get<InteractCommand>(cmd.kind).tolerances.position = 0.0f;
  auto bad = c->SetCommand(cmd);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bad.status().message(), HasSubstr("interact.tolerances.position"));
  std::get<InteractCommand>(cmd.kind).tolerances = {};
  std::get<InteractCommand>(cmd.kind).tolerances.facing_degrees = 500.0f;
  EXPECT_THAT(c->SetCommand(cmd).status().message(),
              HasSubstr("interact.tolerances.facing_degrees"));
  EXPECT_LE(kDefaultTaskBudgetSeconds, 60.0);
}

// Grounding: on a raised floor the root stands on it, not at y = 0.
TEST(CharacterFloorTest, RootStandsOnTheFloorUnderIt) {
  std::vector<scene::ObjectInput> objects;
  scene::ObjectInput floor;
  floor.id = "floor";
  floor.category = scene::ObjectCategory::kFloor;
  floor.local_mesh = scene::BoxMesh(Vec3(-3, -0.1f, -3), Vec3(3, 0, 3));
  objects.push_back(floor);
  floor.id = "stage";
  floor.local_mesh = scene::BoxMesh(Vec3(-1.5f, 0, -1.5f), Vec3(1.5f, 0.12f, 1.5f));
  objects.push_back(floor);
  auto world = testing::WorldOf(std::move(objects));
  if (!world.ok() && world.status().code() == absl::StatusCode::kNotFound) {
    GTEST_SKIP() << world.status();
  }
  ASSERT_TRUE(world.ok()) << world.status();
  CharacterOptions options;
  options.start_position = Vec3(0, 5, 0);  // y is replaced by the floor's
  auto c = Character::Create(*world, options);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_NEAR((*c)->current().root.translation().y(), 0.12f, 1e-4f);
  model::MotionNetScratch scratch;
  for (int f = 0; f < kFramesPerSecond; ++f) ASSERT_TRUE((*c)->Step(&scratch).ok());
  EXPECT_NEAR((*c)->current().root.translation().y(), 0.12f, 1e-4f);
  EXPECT_GT((*c)->current().global_positions[0].y(), 0.12f + 0.75f);
}

// A pen of four walls on an open floor: its inside is not reachable from
// outside, so a go-to into it follows the partial path and fails there.
TEST(CharacterUnreachableTest, GoToIntoAClosedPenFailsWithAReasonBeforeItsBudget) {
  std::vector<scene::ObjectInput> objects;
  auto box = [&](const char* id, scene::ObjectCategory category, Vec3 min, Vec3 max) {
    scene::ObjectInput o;
    o.id = id;
    o.category = category;
    o.local_mesh = scene::BoxMesh(min, max);
    objects.push_back(std::move(o));
  };
  box("floor", scene::ObjectCategory::kFloor, Vec3(-3, -0.1f, -3), Vec3(3, 0, 3));
  box("pen_n", scene::ObjectCategory::kWall, Vec3(1, 0, 1), Vec3(2.5f, 1.5f, 1.1f));
  box("pen_s", scene::ObjectCategory::kWall, Vec3(1, 0, 2.4f), Vec3(2.5f, 1.5f, 2.5f));
  box("pen_w", scene::ObjectCategory::kWall, Vec3(1, 0, 1), Vec3(1.1f, 1.5f, 2.5f));
  box("pen_e", scene::ObjectCategory::kWall, Vec3(2.4f, 0, 1), Vec3(2.5f, 1.5f, 2.5f));
  auto world = testing::WorldOf(std::move(objects));
  if (!world.ok() && world.status().code() == absl::StatusCode::kNotFound) {
    GTEST_SKIP() << world.status();
  }
  ASSERT_TRUE(world.ok()) << world.status();
  CharacterOptions options;
  options.start_position = Vec3(-1, 0, -1);
  auto c = Character::Create(*world, options);
  ASSERT_TRUE(c.ok()) << c.status();
  Command go;
  go.kind = GoToCommand{Vec3(1.75f, 0, 1.75f), false};
  go.time_budget_s = 60.0;
  auto plan = (*c)->SetCommand(go);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_TRUE(plan->partial);
  model::MotionNetScratch scratch;
  double failed_at = -1;
  for (int f = 0; f < 30 * kFramesPerSecond && failed_at < 0; ++f) {
    ASSERT_TRUE((*c)->Step(&scratch).ok());
    if ((*c)->task().state == TaskState::kFailed) failed_at = (*c)->time();
  }
  ASSERT_GT(failed_at, 0.0) << "still " << static_cast<int>((*c)->task().state);
  EXPECT_LT(failed_at, 30.0);
  EXPECT_THAT((*c)->task().detail, HasSubstr("no path"));
}

}  // namespace
}  // namespace samp::motion
