// samp-motion-eval's measures on hand-made frames in a small room built
// here: a 6 x 6 m floor, an east wall, a seat, a block and a turned crate.
// Each measure is checked to count what it should and to leave alone what
// it should not; the random starts are checked for their contract.
#include "tools/motion_eval/metrics.h"

#include <cmath>
#include <memory>
#include <vector>

#include "core/clip/clip.h"
#include "core/motion/world.h"
#include "core/nav/navmesh.h"
#include "core/scene/mesh.h"
#include "core/scene/scene.h"
#include "core/skeleton/skeleton.h"
#include "gtest/gtest.h"
#include "tools/motion_eval/starts.h"

namespace samp::motion_eval {
namespace {

using geometry::Quat;
using motion::Phase;
using scene::ObjectCategory;
using skeleton::Joint;

constexpr float kPi = 3.14159265358979f;

// The seat's top is at 0.45 m; the goal puts the pelvis 0.10 m above it.
constexpr float kSeatTop = 0.45f;

scene::ObjectInput Box(const std::string& id, ObjectCategory category, const Vec3& min,
                       const Vec3& max, const geometry::Rigid& pose = geometry::Rigid::Identity()) {
  scene::ObjectInput input;
  input.id = id;
  input.category = category;
  input.local_mesh = scene::BoxMesh(min, max);
  input.pose = pose;
  return input;
}

// The room, its navmesh (agent radius 0.3 m) and floor heights, built once.
struct Room {
  std::unique_ptr<const scene::Scene> scene;
  std::unique_ptr<const nav::NavMesh> navmesh;
  std::unique_ptr<const motion::FloorMap> floor;
  EpisodeScene Where(const std::string& target = "") const {
    EpisodeScene where;
    where.scene = scene.get();
    where.navmesh = navmesh.get();
    where.floor = floor.get();
    where.target = target.empty() ? nullptr : scene->FindObject(target);
    return where;
  }
};

const Room& TestRoom() {
  static const Room* room = [] {
    std::vector<scene::ObjectInput> inputs;
    inputs.push_back(Box("floor", ObjectCategory::kFloor, Vec3(-3, -0.1f, -3), Vec3(3, 0, 3)));
    inputs.push_back(
        Box("wall_east", ObjectCategory::kWall, Vec3(2.9f, 0, -3), Vec3(3.0f, 2.5f, 3)));
    inputs.push_back(
        Box("seat", ObjectCategory::kChair, Vec3(-0.25f, 0, -0.25f), Vec3(0.25f, kSeatTop, 0.25f)));
    // A closed box taller than the agent: Recast finds 2 m of clearance
    // over the floor inside it, so its inside is a navigable island.
    inputs.push_back(
        Box("block", ObjectCategory::kObstacle, Vec3(1.0f, 0, 0.5f), Vec3(2.6f, 2.0f, 2.1f)));
    // A crate turned by 45 degrees about its centre at (-1.5, -1.5).
    inputs.push_back(Box("crate", ObjectCategory::kObstacle, Vec3(-0.3f, 0, -0.3f),
                         Vec3(0.3f, 0.6f, 0.3f),
                         geometry::YawTranslation(kPi / 4, Vec3(-1.5f, 0, -1.5f))));
    auto scene = scene::Scene::Build(std::move(inputs), scene::SceneBuildOptions{});
    EXPECT_TRUE(scene.ok()) << scene.status();
    nav::AgentParams agent;
    agent.radius = 0.3f;
    auto navmesh = nav::NavMesh::Build(nav::NavInputFromScene(**scene), agent);
    EXPECT_TRUE(navmesh.ok()) << navmesh.status();
    auto floor = motion::FloorMap::Build(**scene);
    EXPECT_TRUE(floor.ok()) << floor.status();
    return new Room{*std::move(scene), *std::move(navmesh), *std::move(floor)};
  }();
  return *room;
}

const skeleton::Skeleton& Body() {
  static const skeleton::Skeleton* body = new skeleton::Skeleton(*skeleton::Skeleton::Create());
  return *body;
}

clip::Frame FrameOf(const skeleton::Pose& pose) {
  clip::Frame frame;
  frame.joints = skeleton::ForwardKinematics(Body(), pose);
  frame.root = skeleton::RootFrame(frame.joints, 0.0f);
  return frame;
}

// The rest (T) pose standing over (x, z), turned by `yaw` about +Y.
clip::Frame Standing(float x, float z, float yaw = 0.0f) {
  skeleton::Pose pose = skeleton::Pose::Rest(Body());
  pose.root_position.x() = x;
  pose.root_position.z() = z;
  pose.local_rotations[0] = Quat(Eigen::AngleAxisf(yaw, Vec3::UnitY()));
  return FrameOf(pose);
}

// Seated facing +Z turned by `yaw`, the pelvis at `pelvis`: thighs forward,
// shins down, arms forward.
clip::Frame Seated(const Vec3& pelvis, float yaw = 0.0f) {
  skeleton::Pose pose = skeleton::Pose::Rest(Body());
  pose.root_position = pelvis;
  pose.local_rotations[0] = Quat(Eigen::AngleAxisf(yaw, Vec3::UnitY()));
  for (Joint hip : {Joint::kLeftHip, Joint::kRightHip}) {
    pose.local_rotations[skeleton::Index(hip)] = Quat(Eigen::AngleAxisf(-kPi / 2, Vec3::UnitX()));
  }
  for (Joint knee : {Joint::kLeftKnee, Joint::kRightKnee}) {
    pose.local_rotations[skeleton::Index(knee)] = Quat(Eigen::AngleAxisf(kPi / 2, Vec3::UnitX()));
  }
  pose.local_rotations[skeleton::Index(Joint::kLeftShoulder)] =
      Quat(Eigen::AngleAxisf(-kPi / 2, Vec3::UnitY()));
  pose.local_rotations[skeleton::Index(Joint::kRightShoulder)] =
      Quat(Eigen::AngleAxisf(kPi / 2, Vec3::UnitY()));
  return FrameOf(pose);
}

Vec3& JointOf(clip::Frame& frame, Joint joint) {
  return frame.joints.positions[skeleton::Index(joint)];
}

clip::Clip ClipOf(const std::vector<clip::Frame>& frames) {
  clip::Clip clip;
  clip.proportions = Body().proportions();
  clip.frame_rate = 30.0f;
  clip.frames = frames;
  return clip;
}

EpisodeCounts Measure(const std::vector<clip::Frame>& frames, const std::vector<Phase>& phases,
                      const EpisodeScene& where) {
  absl::StatusOr<EpisodeCounts> counts = MeasureEpisode(ClipOf(frames), phases, where);
  EXPECT_TRUE(counts.ok()) << counts.status();
  return counts.ok() ? *counts : EpisodeCounts{};
}

// The seated goal on the seat: pelvis 0.10 m above its top, behind the
// centre so that the thighs end beyond the seat's front, facing +Z.
motion::InteractionGoal SeatGoal() { return {Vec3(0.0f, kSeatTop + 0.10f, -0.15f), Vec3::UnitZ()}; }

StrictReach Judge(const clip::Frame& frame, clip::Action action = clip::Action::kSit) {
  absl::StatusOr<StrictReach> r = JudgeReach(frame, SeatGoal(), action, TestRoom().Where("seat"));
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : StrictReach{};
}

TEST(StageTest, GroupsEveryPhase) {
  EXPECT_EQ(StageOf(Phase::kIdle), Stage::kWalking);
  EXPECT_EQ(StageOf(Phase::kLocomoting), Stage::kWalking);
  EXPECT_EQ(StageOf(Phase::kNavigating), Stage::kWalking);
  EXPECT_EQ(StageOf(Phase::kApproaching), Stage::kWalking);
  EXPECT_EQ(StageOf(Phase::kSittingDown), Stage::kGettingDown);
  EXPECT_EQ(StageOf(Phase::kLyingDown), Stage::kGettingDown);
  EXPECT_EQ(StageOf(Phase::kSeated), Stage::kResting);
  EXPECT_EQ(StageOf(Phase::kLying), Stage::kResting);
  EXPECT_EQ(StageOf(Phase::kStandingUp), Stage::kStandingUp);
  EXPECT_STREQ(StageName(Stage::kGettingDown), "getting down");
}

TEST(FailureReasonTest, KeepsTheLeadingWords) {
  EXPECT_EQ(FailureReason("time budget of 30 s exhausted 0.84 m from the goal (navigating)"),
            "time budget");
  EXPECT_EQ(FailureReason("time budget of 30 s exhausted still seated or lying (sit + lie "
                          "weight 0.80)"),
            "time budget");
  EXPECT_EQ(FailureReason("no path: the goal's floor is not reachable from here"), "no path");
  EXPECT_EQ(FailureReason("stalled near the goal"), "stalled near the goal");
  EXPECT_EQ(FailureReason(""), "unknown");
}

TEST(MetricGeometryTest, HorizontalAngleIgnoresHeight) {
  EXPECT_NEAR(HorizontalAngleDeg(Vec3(1, 0, 0), Vec3(1, 5, 1)), 45.0f, 1e-3f);
  EXPECT_NEAR(HorizontalAngleDeg(Vec3(0, 0, 1), Vec3(0, 0, -2)), 180.0f, 1e-3f);
  EXPECT_EQ(HorizontalAngleDeg(Vec3(0, 1, 0), Vec3(0, 0, 1)), 180.0f);  // no horizontal extent
}

TEST(MetricGeometryTest, FootprintDistanceFollowsTheObjectsYaw) {
  const scene::SceneObject& crate = *TestRoom().scene->FindObject("crate");
  // Along the crate's own +X (world (cos 45, 0, -sin 45)) its face is 0.3 m
  // from the centre, so a point 0.5 m out is 0.2 m away; the world box's
  // corner would put it at 0.5 - 0.3 sqrt 2.
  const Vec3 out = Vec3(-1.5f, 0, -1.5f) + 0.5f * Vec3(std::sqrt(0.5f), 0, -std::sqrt(0.5f));
  EXPECT_NEAR(FootprintDistance(crate, out), 0.2f, 1e-4f);
  EXPECT_NEAR(FootprintDistance(crate, out + Vec3(0, 3, 0)), 0.2f, 1e-4f);  // horizontal only
  EXPECT_EQ(FootprintDistance(crate, Vec3(-1.5f, 0, -1.5f)), 0.0f);
  // A point the world bounds hold but the turned crate does not.
  EXPECT_GT(FootprintDistance(crate, Vec3(-1.5f + 0.38f, 0, -1.5f + 0.38f)), 0.1f);
}

TEST(MetricGeometryTest, SurfaceBelowIsTheHighestFaceUnderThePoint) {
  const scene::SceneObject& seat = *TestRoom().scene->FindObject("seat");
  EXPECT_NEAR(SurfaceBelow(seat, 0.1f, -0.1f, 1.0f), kSeatTop, 1e-5f);
  // Below the top, the next face down is the seat's bottom.
  EXPECT_NEAR(SurfaceBelow(seat, 0.1f, -0.1f, 0.3f), 0.0f, 1e-5f);
  EXPECT_TRUE(std::isnan(SurfaceBelow(seat, 0.4f, 0.0f, 1.0f)));  // beside it
}

TEST(JudgeReachTest, PassesASeatedBodyOnTheGoal) {
  const StrictReach r = Judge(Seated(SeatGoal().position));
  EXPECT_NEAR(r.horizontal_error_m, 0.0f, 1e-5f);
  EXPECT_NEAR(r.rest_offset_m, 0.0f, 1e-5f);
  EXPECT_NEAR(r.facing_error_deg, 0.0f, 0.1f);
  EXPECT_EQ(r.deepest_joint_m, 0.0f);
  EXPECT_TRUE(r.Passes());
}

TEST(JudgeReachTest, EachPartFailsOnItsOwn) {
  const Vec3 goal = SeatGoal().position;
  // 10 cm beside the goal (still over the seat).
  StrictReach r = Judge(Seated(goal + Vec3(0.1f, 0, 0)));
  EXPECT_NEAR(r.horizontal_error_m, 0.1f, 1e-4f);
  EXPECT_FALSE(r.horizontal);
  EXPECT_TRUE(r.resting && r.facing && r.clear);
  // Floating 8 cm above the seat; then sunk 8 cm into it (the surface under
  // the pelvis is then the seat's bottom).
  r = Judge(Seated(goal + Vec3(0, 0.08f, 0)));
  EXPECT_NEAR(r.rest_offset_m, 0.08f, 1e-4f);
  EXPECT_FALSE(r.resting);
  EXPECT_TRUE(r.horizontal && r.facing);
  r = Judge(Seated(goal - Vec3(0, 0.08f, 0)));
  EXPECT_FALSE(r.resting);
  // Turned 30 degrees.
  r = Judge(Seated(goal, kPi / 6));
  EXPECT_NEAR(r.facing_error_deg, 30.0f, 0.5f);
  EXPECT_FALSE(r.facing);
  EXPECT_TRUE(r.horizontal && r.resting && r.clear);
  // A hand in the middle of the seat, 0.2 m from every face.
  clip::Frame hand = Seated(goal);
  JointOf(hand, Joint::kRightWrist) = Vec3(0.0f, 0.22f, 0.0f);
  r = Judge(hand);
  EXPECT_GT(r.deepest_joint_m, 0.15f);
  EXPECT_FALSE(r.clear);
  EXPECT_TRUE(r.horizontal && r.resting && r.facing);
}

TEST(JudgeReachTest, LyingFacesAlongPelvisToNeck) {
  // Lying on the back along +X: the neck lies toward +X of the pelvis.
  clip::Frame lying = Seated(SeatGoal().position);
  JointOf(lying, Joint::kNeck) = JointOf(lying, Joint::kPelvis) + Vec3(0.5f, 0.02f, 0);
  motion::InteractionGoal goal = SeatGoal();
  goal.forward = Vec3::UnitX();
  absl::StatusOr<StrictReach> r =
      JudgeReach(lying, goal, clip::Action::kLieDown, TestRoom().Where("seat"));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_NEAR(r->facing_error_deg, 0.0f, 0.1f);
  // Judged as sitting, the root faces +Z: 90 degrees off.
  EXPECT_NEAR(FacingErrorDeg(lying, goal, clip::Action::kSit), 90.0f, 0.5f);
}

TEST(JudgeReachTest, NeedsATarget) {
  EXPECT_FALSE(
      JudgeReach(Seated(SeatGoal().position), SeatGoal(), clip::Action::kSit, TestRoom().Where())
          .ok());
}

TEST(MeasureEpisodeTest, SplitsPenetrationByStage) {
  // The T-pose's left arm reaches about 0.7 m along +X: standing 0.4 m
  // west of the block puts the forearm in it.
  const clip::Frame clear = Standing(-1.0f, 2.0f);
  const clip::Frame arm_in_block = Standing(0.6f, 1.0f);
  const EpisodeCounts c = Measure(
      {clear, arm_in_block, arm_in_block, clear, arm_in_block},
      {Phase::kIdle, Phase::kNavigating, Phase::kSeated, Phase::kStandingUp, Phase::kSittingDown},
      TestRoom().Where());
  EXPECT_EQ(c.frames, 5u);
  EXPECT_EQ(c.stage_frames, (std::array<size_t, kStageCount>{2, 1, 1, 1}));
  EXPECT_EQ(c.penetrating, (std::array<size_t, kStageCount>{1, 1, 1, 0}));
}

TEST(MeasureEpisodeTest, CountsFeetBelowTheFloorOrInsideFurniture) {
  const clip::Frame standing = Standing(-1.0f, 2.0f);
  ASSERT_GE(JointOf(const_cast<clip::Frame&>(standing), Joint::kLeftFoot).y(), -0.01f);
  clip::Frame sunk = standing;
  JointOf(sunk, Joint::kLeftAnkle).y() = -0.02f;
  clip::Frame barely = standing;  // within the 1 cm
  JointOf(barely, Joint::kRightFoot).y() = -0.005f;
  clip::Frame in_block = standing;
  JointOf(in_block, Joint::kRightFoot) = Vec3(1.5f, 1.0f, 1.0f);
  const EpisodeCounts c = Measure({standing, sunk, barely, in_block},
                                  std::vector<Phase>(4, Phase::kIdle), TestRoom().Where());
  EXPECT_EQ(c.feet_below_surface, 2u);
}

TEST(MeasureEpisodeTest, MidStanceFootSpeedSkipsTheRunsEndsAndOtherStages) {
  // Twelve frames; the left ankle is in contact on frames 2..9. The ball
  // slides 10 cm a frame except between frames 4..5 and 5..6 (2 mm: 0.06
  // m/s), which are the run's middle once 3 frames are cut from each end.
  std::vector<clip::Frame> frames;
  float x = -1.0f;
  for (int f = 0; f < 12; ++f) {
    if (f > 0) x += (f == 5 || f == 6) ? 0.002f : 0.1f;
    clip::Frame frame = Standing(-1.0f, 2.0f);
    JointOf(frame, Joint::kLeftFoot).x() = x;
    frame.contacts[static_cast<int>(clip::ContactPoint::kLeftAnkle)] = (f >= 2 && f <= 9) ? 1 : 0;
    frames.push_back(frame);
  }
  EpisodeCounts c = Measure(frames, std::vector<Phase>(12, Phase::kNavigating), TestRoom().Where());
  EXPECT_EQ(c.stance_samples, 2u);
  EXPECT_NEAR(c.MeanStanceSpeed(), 0.06, 1e-4);
  // Seated frames are not walking: frame 6 drops out.
  std::vector<Phase> phases(12, Phase::kNavigating);
  phases[6] = Phase::kSeated;
  c = Measure(frames, phases, TestRoom().Where());
  EXPECT_EQ(c.stance_samples, 1u);
  // The right foot, never in contact, adds nothing; a label of 0.5 is not
  // contact.
  for (clip::Frame& f : frames)
    f.contacts[static_cast<int>(clip::ContactPoint::kLeftAnkle)] *= 0.5f;
  c = Measure(frames, std::vector<Phase>(12, Phase::kNavigating), TestRoom().Where());
  EXPECT_EQ(c.stance_samples, 0u);
}

TEST(MeasureEpisodeTest, RootOffTheNavigableFloorExceptInTheTargetsEngagedRegion) {
  auto at = [](const Vec3& root) {
    clip::Frame f = Standing(-1.0f, 2.0f);
    f.root = geometry::YawTranslation(0.0f, root);
    return f;
  };
  const clip::Frame open = at(Vec3(-1.0f, 0, 2.0f));
  // 0.2 m in front of the seat: the navmesh ends 0.3 m from it (the agent
  // radius), its engaged region 0.4 m.
  const clip::Frame at_front = at(Vec3(0.0f, 0, 0.45f));
  const clip::Frame on_seat = at(Vec3(0.0f, 0, 0.1f));
  const clip::Frame at_crate = at(Vec3(-1.5f, 0, -1.5f));
  const std::vector<clip::Frame> frames = {open, at_front, on_seat, at_crate};
  // A task at the seat: in front of it and on it are its engaged region,
  // in any phase; the crate is not.
  for (Phase phase : {Phase::kNavigating, Phase::kSeated}) {
    EpisodeCounts c = Measure(frames, std::vector<Phase>(4, phase), TestRoom().Where("seat"));
    EXPECT_EQ(c.off_navmesh, 1u) << motion::PhaseName(phase);
    EXPECT_EQ(c.off_navmesh_at_target, 2u) << motion::PhaseName(phase);
  }
  // Without a target nothing is allowed.
  EpisodeCounts c = Measure(frames, std::vector<Phase>(4, Phase::kSeated), TestRoom().Where());
  EXPECT_EQ(c.off_navmesh, 3u);
  EXPECT_EQ(c.off_navmesh_at_target, 0u);
}

TEST(MeasureEpisodeTest, CountsJointsInAWallOrBeyondTheFloor) {
  const clip::Frame inside = Standing(-1.0f, 2.0f);
  clip::Frame in_wall = inside;
  JointOf(in_wall, Joint::kLeftWrist) = Vec3(2.95f, 1.2f, 0.0f);
  clip::Frame beyond = inside;
  JointOf(beyond, Joint::kHead) = Vec3(0.0f, 1.6f, -3.2f);
  clip::Frame near_wall = inside;  // 5 cm short of the wall's face
  JointOf(near_wall, Joint::kLeftWrist) = Vec3(2.85f, 1.2f, 0.0f);
  const EpisodeCounts c = Measure({inside, in_wall, beyond, near_wall},
                                  std::vector<Phase>(4, Phase::kIdle), TestRoom().Where());
  EXPECT_EQ(c.outside_walls, 2u);
}

TEST(MeasureEpisodeTest, RejectsMismatchedPhasesAndMissingParts) {
  EXPECT_FALSE(MeasureEpisode(ClipOf({Standing(0, 2)}), {}, TestRoom().Where()).ok());
  EpisodeScene no_navmesh = TestRoom().Where();
  no_navmesh.navmesh = nullptr;
  EXPECT_FALSE(MeasureEpisode(ClipOf({Standing(0, 2)}), {Phase::kIdle}, no_navmesh).ok());
}

TEST(EpisodeCountsTest, AddPoolsEveryCount) {
  EpisodeCounts a;
  a.frames = 3;
  a.stage_frames = {1, 1, 1, 0};
  a.penetrating = {0, 1, 0, 0};
  a.feet_below_surface = 1;
  a.stance_speed_sum = 0.3;
  a.stance_samples = 3;
  a.off_navmesh = 2;
  a.off_navmesh_at_target = 1;
  a.outside_walls = 1;
  EpisodeCounts b = a;
  b.stance_speed_sum = 0.9;
  b.stance_samples = 3;
  a.Add(b);
  EXPECT_EQ(a.frames, 6u);
  EXPECT_EQ(a.stage_frames, (std::array<size_t, kStageCount>{2, 2, 2, 0}));
  EXPECT_EQ(a.penetrating[1], 2u);
  EXPECT_EQ(a.feet_below_surface, 2u);
  EXPECT_EQ(a.off_navmesh, 4u);
  EXPECT_EQ(a.off_navmesh_at_target, 2u);
  EXPECT_EQ(a.outside_walls, 2u);
  EXPECT_NEAR(a.MeanStanceSpeed(), 0.2, 1e-9);
}

TEST(SpeedBinTest, EdgesOpenEachBin) {
  EXPECT_EQ(SpeedBin(0.0f), 0);
  EXPECT_EQ(SpeedBin(0.29f), 0);
  EXPECT_EQ(SpeedBin(0.3f), 1);
  EXPECT_EQ(SpeedBin(0.69f), 1);
  EXPECT_EQ(SpeedBin(1.0f), 3);
  EXPECT_EQ(SpeedBin(1.69f), 4);
  EXPECT_EQ(SpeedBin(2.49f), 5);
  EXPECT_EQ(SpeedBin(2.5f), 6);
  EXPECT_EQ(SpeedBin(9.0f), 6);
  EXPECT_EQ(SpeedBin(-1.0f), 0);
  EXPECT_EQ(SpeedBin(std::nanf("")), 0);
  EXPECT_EQ(SpeedBinName(0), "0-0.3");
  EXPECT_EQ(SpeedBinName(3), "1-1.3");
  EXPECT_EQ(SpeedBinName(kSpeedBinCount - 1), "2.5+");
}

// `count` frames of the default body whose root moves along +X at `speed`
// m/s from x = -1 (z = 2), the pelvis `height` m above the floor.
std::vector<clip::Frame> Walking(int count, float speed, float height) {
  std::vector<clip::Frame> frames;
  for (int f = 0; f < count; ++f) {
    const float x = -1.0f + speed * static_cast<float>(f) / 30.0f;
    clip::Frame frame = Standing(x, 2.0f);
    JointOf(frame, Joint::kPelvis).y() = height;
    frame.root = geometry::YawTranslation(kPi / 2, Vec3(x, 0, 2.0f));
    frames.push_back(frame);
  }
  return frames;
}

TEST(RootSpeedsTest, CentredOverTheWindowAndCutAtTheEnds) {
  // 0.5 m/s for 20 frames, then 1.5 m/s.
  std::vector<clip::Frame> frames = Walking(40, 0.5f, 0.9f);
  for (int f = 20; f < 40; ++f) {
    const float x = -1.0f + (0.5f * 20 + 1.5f * static_cast<float>(f - 20)) / 30.0f;
    frames[f].root.translation().x() = x;
  }
  const std::vector<float> v = RootSpeeds(ClipOf(frames), 3);
  ASSERT_EQ(v.size(), 40u);
  EXPECT_NEAR(v[0], 0.5f, 1e-4f);  // the window cut to frames 0..3
  EXPECT_NEAR(v[10], 0.5f, 1e-4f);
  EXPECT_NEAR(v[17], 0.5f, 1e-4f);  // frames 14..20: still all slow
  // Frame 20's window holds 3 slow and 3 fast frames.
  EXPECT_NEAR(v[20], 1.0f, 1e-4f);
  EXPECT_NEAR(v[23], 1.5f, 1e-4f);
  EXPECT_NEAR(v[39], 1.5f, 1e-4f);
  // Sideways sway of the root within the window does not add speed: only
  // the window's two ends count.
  frames[9].root.translation().z() += 0.05f;
  EXPECT_NEAR(RootSpeeds(ClipOf(frames), 3)[10], 0.5f, 1e-4f);
  EXPECT_EQ(RootSpeeds(ClipOf({frames[0]}), 3), std::vector<float>{0.0f});
}

TEST(PelvisHeightsTest, BinsSharesOfEachBodysRestPelvisHeight) {
  const float rest = DefaultRestPelvisHeight();
  EXPECT_NEAR(rest, 0.95f, 0.03f);
  constexpr float kFloor = 0.2f;
  auto floor = [](float, float) { return kFloor; };
  auto all = [](size_t) { return true; };
  PelvisHeights h;
  // The default body at 0.5 m/s, its pelvis at 0.9 of its rest height.
  ASSERT_TRUE(AddPelvisHeights(ClipOf(Walking(40, 0.5f, kFloor + 0.9f * rest)), all, floor,
                               MetricOptions{}, &h)
                  .ok());
  // A taller body at 1.5 m/s, at 0.8 of its own rest height: reported at
  // 0.8 of the default body's.
  skeleton::Proportions tall;
  tall.height = 1.9f;
  tall.leg_ratio = 1.1f;
  const absl::StatusOr<float> tall_rest = RestPelvisHeight(tall);
  ASSERT_TRUE(tall_rest.ok());
  EXPECT_GT(*tall_rest, rest + 0.1f);
  clip::Clip tall_clip = ClipOf(Walking(40, 1.5f, kFloor + 0.8f * *tall_rest));
  tall_clip.proportions = tall;
  // Only the even frames count.
  ASSERT_TRUE(AddPelvisHeights(
                  tall_clip, [](size_t f) { return f % 2 == 0; }, floor, MetricOptions{}, &h)
                  .ok());
  EXPECT_EQ(h.frames, (std::array<size_t, kSpeedBinCount>{0, 40, 0, 0, 20, 0, 0}));
  EXPECT_EQ(h.TotalFrames(), 60u);
  EXPECT_NEAR(h.MeanShare(1), 0.9, 1e-5);
  EXPECT_NEAR(h.MeanHeight(1), 0.9 * rest, 1e-5);
  EXPECT_NEAR(h.MeanShare(4), 0.8, 1e-5);
  EXPECT_NEAR(h.MeanHeight(4), 0.8 * rest, 1e-5);
  EXPECT_TRUE(std::isnan(h.MeanHeight(0)));
  // Pooling adds frames and sums.
  PelvisHeights twice = h;
  twice.Add(h);
  EXPECT_EQ(twice.frames[4], 40u);
  EXPECT_NEAR(twice.MeanShare(4), 0.8, 1e-5);
}

TEST(PelvisHeightsTest, RejectsBadInput) {
  PelvisHeights h;
  auto floor = [](float, float) { return 0.0f; };
  auto all = [](size_t) { return true; };
  MetricOptions no_window;
  no_window.speed_half_window = 0;
  EXPECT_TRUE(absl::IsInvalidArgument(
      AddPelvisHeights(ClipOf(Walking(5, 1, 0.9f)), all, floor, no_window, &h)));
  clip::Clip bad = ClipOf(Walking(5, 1, 0.9f));
  bad.proportions.leg_ratio = 2.0f;
  EXPECT_TRUE(absl::IsInvalidArgument(AddPelvisHeights(bad, all, floor, MetricOptions{}, &h)));
  bad = ClipOf(Walking(5, 1, 0.9f));
  bad.frame_rate = 0.0f;
  EXPECT_TRUE(absl::IsInvalidArgument(AddPelvisHeights(bad, all, floor, MetricOptions{}, &h)));
  EXPECT_EQ(h.TotalFrames(), 0u);
}

TEST(MeasureEpisodeTest, WalkingPelvisCountsUprightPhasesOverTheFloor) {
  // Standing in the rest pose: the pelvis at its rest height over the
  // floor's top (y = 0), share 1.
  std::vector<clip::Frame> frames(12, Standing(-1.0f, 2.0f));
  std::vector<Phase> phases = {Phase::kIdle,       Phase::kLocomoting,  Phase::kNavigating,
                               Phase::kNavigating, Phase::kApproaching, Phase::kSittingDown,
                               Phase::kSeated,     Phase::kLyingDown,   Phase::kLying,
                               Phase::kStandingUp, Phase::kIdle,        Phase::kApproaching};
  const EpisodeCounts c = Measure(frames, phases, TestRoom().Where());
  EXPECT_EQ(c.walking_pelvis.frames[0], 5u);
  EXPECT_EQ(c.walking_pelvis.TotalFrames(), 5u);
  EXPECT_NEAR(c.walking_pelvis.MeanShare(0), 1.0, 1e-5);
  EpisodeCounts pooled = c;
  pooled.Add(c);
  EXPECT_EQ(pooled.walking_pelvis.frames[0], 10u);
}

// Bins of `frames` frames each at these mean heights (metres of the
// default body).
PelvisHeights Bins(const std::array<double, kSpeedBinCount>& heights,
                   const std::array<size_t, kSpeedBinCount>& frames) {
  PelvisHeights h;
  h.frames = frames;
  for (int b = 0; b < kSpeedBinCount; ++b) {
    h.share_sum[b] = heights[b] / DefaultRestPelvisHeight() * static_cast<double>(frames[b]);
  }
  return h;
}

TEST(ComparePelvisHeightsTest, LargestDifferenceOverBinsWithEnoughFrames) {
  const PelvisHeights data =
      Bins({0.93, 0.89, 0.87, 0.83, 0.81, 0.79, 0.76}, {500, 100, 100, 400, 300, 100, 30});
  // 2 cm high at 0.3-0.7, 4 cm low at 1-1.3, 10 cm low at 1.7-2.5 but on 29
  // frames only, nothing faster.
  const PelvisHeights runtime =
      Bins({0.935, 0.91, 0.87, 0.79, 0.81, 0.69, 0.0}, {40, 30, 200, 300, 300, 29, 0});
  PelvisComparison c = ComparePelvisHeights(runtime, data);
  EXPECT_EQ(c.compared_bins, 5);
  EXPECT_NEAR(c.difference_m[0], 0.005, 1e-6);
  EXPECT_NEAR(c.difference_m[1], 0.02, 1e-6);
  EXPECT_NEAR(c.difference_m[3], -0.04, 1e-6);
  EXPECT_TRUE(std::isnan(c.difference_m[5]));
  EXPECT_TRUE(std::isnan(c.difference_m[6]));
  EXPECT_NEAR(c.largest_abs_m, 0.04, 1e-6);
  EXPECT_EQ(c.largest_bin, 3);
  EXPECT_FALSE(c.within_bar);
  // Within 3 cm once the low bin is 2.5 cm low.
  PelvisHeights closer = runtime;
  closer.share_sum[3] = (0.83 - 0.025) / DefaultRestPelvisHeight() * 300;
  c = ComparePelvisHeights(closer, data);
  EXPECT_NEAR(c.largest_abs_m, 0.025, 1e-6);
  EXPECT_EQ(c.largest_bin, 3);
  EXPECT_TRUE(c.within_bar);
  // A reference bin short of frames is not compared either.
  PelvisHeights thin = data;
  thin.frames[3] = 29;
  c = ComparePelvisHeights(runtime, thin);
  EXPECT_EQ(c.compared_bins, 4);
  EXPECT_EQ(c.largest_bin, 1);
  // Nothing to compare: no verdict.
  c = ComparePelvisHeights(PelvisHeights{}, data);
  EXPECT_EQ(c.compared_bins, 0);
  EXPECT_TRUE(std::isnan(c.largest_abs_m));
  EXPECT_EQ(c.largest_bin, -1);
  EXPECT_FALSE(c.within_bar);
}

TEST(DrawStartsTest, StartsAreOnTheNavmeshAwayFromTheTargetAndRepeatable) {
  const Room& room = TestRoom();
  const scene::SceneObject* seat = room.scene->FindObject("seat");
  const geometry::Aabb area = FloorArea(*room.scene);
  EXPECT_NEAR(area.min.x(), -3.0f, 1e-5f);
  EXPECT_NEAR(area.max.z(), 3.0f, 1e-5f);
  absl::StatusOr<std::vector<Start>> starts =
      DrawStarts(*room.scene, *room.navmesh, *room.floor, area, seat, 7, 200);
  ASSERT_TRUE(starts.ok()) << starts.status();
  ASSERT_EQ(starts->size(), 200u);
  const scene::SceneObject* block = room.scene->FindObject("block");
  for (const Start& s : *starts) {
    EXPECT_GE(FootprintDistance(*seat, Vec3(s.x, 0, s.z)), 1.5f) << s.x << ", " << s.z;
    // Not on the island inside the block.
    EXPECT_GT(FootprintDistance(*block, Vec3(s.x, 0, s.z)), 0.0f) << s.x << ", " << s.z;
    absl::StatusOr<Vec3> nearest = room.navmesh->NearestNavigable(Vec3(s.x, 0, s.z), 0.05f);
    ASSERT_TRUE(nearest.ok()) << s.x << ", " << s.z;
    EXPECT_LT(std::hypot(nearest->x() - s.x, nearest->z() - s.z), 0.02f);
    EXPECT_GE(s.heading_deg, -180.0f);
    EXPECT_LT(s.heading_deg, 180.0f);
  }
  // The same seed gives the same starts, a shorter list is a prefix, and
  // another seed or target gives others.
  absl::StatusOr<std::vector<Start>> again =
      DrawStarts(*room.scene, *room.navmesh, *room.floor, area, seat, 7, 5);
  ASSERT_TRUE(again.ok());
  for (size_t i = 0; i < again->size(); ++i) {
    EXPECT_EQ((*again)[i].x, (*starts)[i].x);
    EXPECT_EQ((*again)[i].z, (*starts)[i].z);
    EXPECT_EQ((*again)[i].heading_deg, (*starts)[i].heading_deg);
  }
  absl::StatusOr<std::vector<Start>> other =
      DrawStarts(*room.scene, *room.navmesh, *room.floor, area, seat, 8, 5);
  ASSERT_TRUE(other.ok());
  EXPECT_NE((*other)[0].x, (*starts)[0].x);
  absl::StatusOr<std::vector<Start>> crate = DrawStarts(
      *room.scene, *room.navmesh, *room.floor, area, room.scene->FindObject("crate"), 7, 5);
  ASSERT_TRUE(crate.ok());
  EXPECT_NE((*crate)[0].x, (*starts)[0].x);
}

TEST(DrawStartsTest, GivesUpWhenNoPointQualifies) {
  const Room& room = TestRoom();
  StartOptions far;
  far.min_target_distance = 100.0f;
  far.max_draws = 500;
  absl::StatusOr<std::vector<Start>> starts =
      DrawStarts(*room.scene, *room.navmesh, *room.floor, FloorArea(*room.scene),
                 room.scene->FindObject("seat"), 1, 3, far);
  EXPECT_TRUE(absl::IsResourceExhausted(starts.status())) << starts.status();
  EXPECT_TRUE(absl::IsInvalidArgument(
      DrawStarts(*room.scene, *room.navmesh, *room.floor, FloorArea(*room.scene), nullptr, 1, -1)
          .status()));
}

}  // namespace
}  // namespace samp::motion_eval
