// Body-versus-scene penetration: an arm pushed into a box is found, a
// body standing beside it is clear, a seated pose resting on a seat block
// passes with the contact tolerance and fails without it, and frame counts,
// tolerances and pooling add up.
#include "studio/penetration.h"

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/clip/clip.h"
#include "core/scene/scene.h"
#include "core/skeleton/skeleton.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::studio {
namespace {

using geometry::Quat;
using geometry::Vec3;
using scene::ObjectCategory;
using skeleton::Joint;
using ::testing::HasSubstr;

constexpr float kPi = 3.14159265358979f;

// A floor and one solid box.
std::unique_ptr<const scene::Scene> SceneWithBox(const Vec3& min, const Vec3& max,
                                                 ObjectCategory category) {
  std::vector<scene::ObjectInput> inputs(2);
  inputs[0].id = "floor";
  inputs[0].category = ObjectCategory::kFloor;
  inputs[0].local_mesh = scene::BoxMesh(Vec3(-3, -0.1f, -3), Vec3(3, 0, 3));
  inputs[1].id = "box";
  inputs[1].category = category;
  inputs[1].local_mesh = scene::BoxMesh(min, max);
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
      scene::Scene::Build(std::move(inputs), scene::SceneBuildOptions{});
  EXPECT_TRUE(scene.ok()) << scene.status();
  return scene.ok() ? std::move(*scene) : nullptr;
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

// The T-pose standing with its pelvis above (x, z).
skeleton::Pose Standing(float x, float z) {
  skeleton::Pose pose = skeleton::Pose::Rest(Body());
  pose.root_position.x() = x;
  pose.root_position.z() = z;
  return pose;
}

// Seated facing +Z with the pelvis at `pelvis`: thighs horizontal forward,
// shins vertical, feet flat, arms held forward (clear of the seat).
skeleton::Pose Seated(const Vec3& pelvis) {
  skeleton::Pose pose = skeleton::Pose::Rest(Body());
  pose.root_position = pelvis;
  const Quat flex(Eigen::AngleAxisf(-kPi / 2, Vec3::UnitX()));  // thigh from -Y to +Z
  const Quat unflex(Eigen::AngleAxisf(kPi / 2, Vec3::UnitX()));
  for (Joint hip : {Joint::kLeftHip, Joint::kRightHip}) {
    pose.local_rotations[skeleton::Index(hip)] = flex;
  }
  for (Joint knee : {Joint::kLeftKnee, Joint::kRightKnee}) {
    pose.local_rotations[skeleton::Index(knee)] = unflex;
  }
  // The left arm points +X at rest, the right -X; both turned to +Z.
  pose.local_rotations[skeleton::Index(Joint::kLeftShoulder)] =
      Quat(Eigen::AngleAxisf(-kPi / 2, Vec3::UnitY()));
  pose.local_rotations[skeleton::Index(Joint::kRightShoulder)] =
      Quat(Eigen::AngleAxisf(kPi / 2, Vec3::UnitY()));
  return pose;
}

clip::Clip ClipOf(const std::vector<clip::Frame>& frames) {
  clip::Clip clip;
  clip.proportions = Body().proportions();
  clip.frames = frames;
  return clip;
}

ClipPenetration Measure(const clip::Clip& clip, const scene::Scene& scene,
                        const PenetrationOptions& options = {}) {
  absl::StatusOr<ClipPenetration> result = MeasurePenetration(clip, scene, options);
  EXPECT_TRUE(result.ok()) << result.status();
  return result.ok() ? *result : ClipPenetration{};
}

TEST(BodyCapsulesTest, CoverEveryBoneOnce) {
  std::set<std::string> names;
  std::set<int> ends;
  for (int c = 0; c < kBodyCapsuleCount; ++c) {
    names.insert(CapsuleName(c));
    const BodyCapsule& capsule = BodyCapsules()[c];
    EXPECT_GT(capsule.radius, 0.0f);
    if (capsule.from != capsule.to) {
      EXPECT_EQ(skeleton::Parent(capsule.to), skeleton::Index(capsule.from)) << CapsuleName(c);
    }
    ends.insert(skeleton::Index(capsule.to));
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kBodyCapsuleCount));
  // Every joint but the pelvis ends a bone; the head also has its sphere.
  EXPECT_EQ(ends.size(), static_cast<size_t>(skeleton::kJointCount - 1));
  EXPECT_EQ(CapsuleName(1), "left_thigh");
  EXPECT_EQ(CapsuleName(kBodyCapsuleCount - 1), "head");
}

TEST(MeasurePenetrationTest, FindsAnArmInsideABox) {
  // The T-pose's left arm (along +X at shoulder height) reaches about 0.7 m
  // from the spine; the box's -X face is 0.4 m from it.
  const auto scene = SceneWithBox(Vec3(0, 0, -0.5f), Vec3(1, 2, 0.5f), ObjectCategory::kObstacle);
  const ClipPenetration result = Measure(ClipOf({FrameOf(Standing(-0.4f, 0))}), *scene);
  EXPECT_EQ(result.frames, 1u);
  EXPECT_EQ(result.penetrating_frames, 1u);
  EXPECT_FLOAT_EQ(result.PenetratingShare(), 1.0f);
  EXPECT_EQ(CapsuleName(result.worst.capsule), "left_forearm");
  // The wrist lies about 0.29 m inside.
  EXPECT_GT(result.worst.depth, 0.2f);
  EXPECT_EQ(result.worst.tolerance, PenetrationOptions{}.tolerance);
  EXPECT_EQ(result.frames_per_capsule[result.worst.capsule], 1u);
  const int right_forearm = 19;
  ASSERT_EQ(CapsuleName(right_forearm), "right_forearm");
  EXPECT_EQ(result.frames_per_capsule[right_forearm], 0u);
}

TEST(MeasurePenetrationTest, FindsACapsuleGrazingAThinBoard) {
  // A 2 cm shelf board at the hand's height: too thin for the occupancy
  // field to have interior cells, so only the distance test sees it.
  const Vec3 wrist = Body().RestPosition(Joint::kLeftWrist);
  const auto scene =
      SceneWithBox(Vec3(wrist.x() - 0.1f, wrist.y() - 0.01f, -0.3f),
                   Vec3(wrist.x() + 0.3f, wrist.y() + 0.01f, 0.3f), ObjectCategory::kObstacle);
  const ClipPenetration result = Measure(ClipOf({FrameOf(Standing(0, 0))}), *scene);
  EXPECT_EQ(result.penetrating_frames, 1u);
  EXPECT_THAT(CapsuleName(result.worst.capsule), HasSubstr("left_"));
}

TEST(MeasurePenetrationTest, BodyBesideABoxIsClear) {
  const auto scene = SceneWithBox(Vec3(0, 0, -0.5f), Vec3(1, 2, 0.5f), ObjectCategory::kObstacle);
  // 1 m from the box: the fingertips stop 0.3 m short of it.
  const ClipPenetration result =
      Measure(ClipOf({FrameOf(Standing(-1.0f, 0)), FrameOf(Standing(-1.0f, -0.5f))}), *scene);
  EXPECT_EQ(result.frames, 2u);
  EXPECT_EQ(result.penetrating_frames, 0u);
  EXPECT_EQ(result.worst.capsule, -1);  // nothing came within a radius
}

TEST(MeasurePenetrationTest, FeetOnTheFloorAreNotPenetration) {
  // Only a floor far below the body would show; with the floor excluded a
  // body standing on it is clear even with the ankles dipped in.
  const auto scene = SceneWithBox(Vec3(2, 0, 2), Vec3(2.5f, 1, 2.5f), ObjectCategory::kObstacle);
  skeleton::Pose sunk = Standing(0, 0);
  sunk.root_position.y() -= 0.05f;
  EXPECT_EQ(Measure(ClipOf({FrameOf(sunk)}), *scene).penetrating_frames, 0u);
}

TEST(MeasurePenetrationTest, SeatedOnASeatPassesWithTheContactTolerance) {
  // Seat top at 0.45 m, the pelvis 0.1 m above it: girdle, thighs and lower
  // torso rest 2 cm deep.
  const auto scene =
      SceneWithBox(Vec3(-0.25f, 0, -0.3f), Vec3(0.25f, 0.45f, 0.2f), ObjectCategory::kChair);
  clip::Frame seated = FrameOf(Seated(Vec3(0, 0.55f, 0)));
  // The pose is what the comment says: knees forward at hip height, ankles
  // at their standing height.
  const Vec3 knee = seated.joints.positions[skeleton::Index(Joint::kLeftKnee)];
  const Vec3 ankle = seated.joints.positions[skeleton::Index(Joint::kLeftAnkle)];
  ASSERT_NEAR(knee.y(), 0.5f, 1e-3f);
  ASSERT_NEAR(knee.z(), 0.4f, 1e-3f);
  ASSERT_NEAR(ankle.y(), 0.07f, 1e-3f);
  seated.contacts[static_cast<int>(clip::ContactPoint::kPelvis)] = 1.0f;
  seated.actions = {0, 0, 0, 1, 0};
  const clip::Clip clip = ClipOf({seated});

  const ClipPenetration with_contacts = Measure(clip, *scene);
  EXPECT_EQ(with_contacts.penetrating_frames, 0u);
  EXPECT_EQ(with_contacts.contact_frames, 1u);
  EXPECT_NEAR(with_contacts.worst.depth, 0.02f, 0.006f);
  EXPECT_EQ(with_contacts.worst.tolerance, PenetrationOptions{}.contact_tolerance);

  PenetrationOptions strict;
  strict.allow_contacts = false;
  const ClipPenetration without = Measure(clip, *scene, strict);
  EXPECT_EQ(without.penetrating_frames, 1u);
  EXPECT_EQ(without.contact_frames, 0u);
  EXPECT_NEAR(without.worst.depth, 0.02f, 0.006f);

  // Without the contact label the seat is furniture like any other.
  clip::Clip unlabelled = clip;
  unlabelled.frames[0].contacts = {0, 0, 0, 0, 0};
  EXPECT_EQ(Measure(unlabelled, *scene).penetrating_frames, 1u);

  // Sitting 5 cm too low is beyond the contact tolerance.
  clip::Clip sunk = clip;
  sunk.frames[0] = FrameOf(Seated(Vec3(0, 0.50f, 0)));
  sunk.frames[0].contacts = clip.frames[0].contacts;
  const ClipPenetration low = Measure(sunk, *scene);
  EXPECT_EQ(low.penetrating_frames, 1u);
  EXPECT_EQ(low.penetrating_contact_frames, 1u);
  EXPECT_EQ(with_contacts.penetrating_contact_frames, 0u);
  EXPECT_GT(low.worst.depth, 0.06f);
}

TEST(MeasurePenetrationTest, CountsFramesAndPools) {
  const auto scene = SceneWithBox(Vec3(0, 0, -0.5f), Vec3(1, 2, 0.5f), ObjectCategory::kObstacle);
  std::vector<clip::Frame> frames;
  for (int i = 0; i < 10; ++i) frames.push_back(FrameOf(Standing(i < 3 ? -0.4f : -1.5f, 0)));
  const ClipPenetration a = Measure(ClipOf(frames), *scene);
  EXPECT_EQ(a.frames, 10u);
  EXPECT_EQ(a.penetrating_frames, 3u);
  EXPECT_FLOAT_EQ(a.PenetratingShare(), 0.3f);
  EXPECT_LT(a.worst.frame, 3u);

  // Deeper: the body 0.25 m from the box.
  const ClipPenetration b =
      Measure(ClipOf({FrameOf(Standing(-1.5f, 0)), FrameOf(Standing(-0.25f, 0))}), *scene);
  EXPECT_EQ(b.penetrating_frames, 1u);
  EXPECT_EQ(b.worst.frame, 1u);
  EXPECT_GT(b.worst.depth, a.worst.depth);

  // A tolerance larger than any depth counts nothing.
  PenetrationOptions loose;
  loose.tolerance = 0.2f;
  const auto hand_only =
      SceneWithBox(Vec3(0.62f, 1.2f, -0.3f), Vec3(1.2f, 1.6f, 0.3f), ObjectCategory::kObstacle);
  const clip::Clip reaching = ClipOf({FrameOf(Standing(0, 0))});
  EXPECT_EQ(Measure(reaching, *hand_only).penetrating_frames, 1u);
  EXPECT_EQ(Measure(reaching, *hand_only, loose).penetrating_frames, 0u);

  const ClipPenetration clear;  // an empty clip
  const std::vector<ClipPenetration> clips = {a, clear, b};
  const ClipPenetration pooled = PoolPenetration(clips);
  EXPECT_EQ(pooled.frames, 12u);
  EXPECT_EQ(pooled.penetrating_frames, 4u);
  EXPECT_EQ(pooled.contact_frames, 0u);
  EXPECT_FLOAT_EQ(pooled.PenetratingShare(), 4.0f / 12.0f);
  EXPECT_EQ(pooled.worst.clip, 2u);
  EXPECT_EQ(pooled.worst.frame, 1u);
  EXPECT_EQ(pooled.worst.depth, b.worst.depth);
  for (int c = 0; c < kBodyCapsuleCount; ++c) {
    EXPECT_EQ(pooled.frames_per_capsule[c], a.frames_per_capsule[c] + b.frames_per_capsule[c]);
  }
  EXPECT_EQ(PoolPenetration({}).frames, 0u);
  EXPECT_EQ(PoolPenetration({}).PenetratingShare(), 0.0f);
}

TEST(MeasurePenetrationTest, RejectsBadOptions) {
  const auto scene = SceneWithBox(Vec3(0, 0, 0), Vec3(1, 1, 1), ObjectCategory::kObstacle);
  PenetrationOptions bad;
  bad.tolerance = -0.01f;
  absl::StatusOr<ClipPenetration> result =
      MeasurePenetration(ClipOf({FrameOf(Standing(0, 0))}), *scene, bad);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(result.status().message(), HasSubstr("penetration_options.tolerance"));
  bad = PenetrationOptions{};
  bad.sample_spacing = 0.0f;
  EXPECT_THAT(MeasurePenetration(ClipOf({}), *scene, bad).status().message(),
              HasSubstr("sample_spacing"));
}

// Contacts: a seated pelvis on a seat block and its wrists resting on the
// block are on geometry; the same labels standing clear of everything are
// not, and ConfirmContacts drops exactly those, after which every label
// passes. Feet on the floor are always supported.
TEST(ContactConsistencyTest, JudgesLabelsByGeometryAndConfirmDropsTheUnsupported) {
  const std::unique_ptr<const scene::Scene> scene =
      SceneWithBox(Vec3(-0.3f, 0.0f, -0.3f), Vec3(0.3f, 0.45f, 0.3f), ObjectCategory::kChair);
  ASSERT_NE(scene, nullptr);
  clip::Frame seated = FrameOf(Seated(Vec3(0.0f, 0.55f, 0.0f)));
  clip::Frame standing = FrameOf(Standing(2.0f, 2.0f));
  for (clip::Frame* f : {&seated, &standing}) {
    f->contacts = {1, 1, 1, 1, 1};
  }
  // The seated wrists are held forward at shoulder height: not on the seat.
  // Put the left one on the block's top to have one supported wrist.
  clip::Clip clip = ClipOf({seated, standing});
  clip.frames[0].joints.positions[skeleton::Index(Joint::kLeftWrist)] = Vec3(0.2f, 0.47f, 0.1f);

  const ContactConsistency before = MeasureContactConsistency(clip, *scene);
  EXPECT_EQ(before.labels, 10u);
  // Supported: seated pelvis, left wrist on the block, both feet twice.
  EXPECT_EQ(before.consistent, 6u);
  EXPECT_EQ(before.frames, 2u);
  EXPECT_FALSE(before.Passes());

  EXPECT_EQ(ConfirmContacts(*scene, &clip), 4u);
  const auto& c0 = clip.frames[0].contacts;
  const auto& c1 = clip.frames[1].contacts;
  EXPECT_EQ(c0[static_cast<int>(clip::ContactPoint::kPelvis)], 1.0f);
  EXPECT_EQ(c0[static_cast<int>(clip::ContactPoint::kLeftWrist)], 1.0f);
  EXPECT_EQ(c0[static_cast<int>(clip::ContactPoint::kRightWrist)], 0.0f);
  EXPECT_EQ(c1[static_cast<int>(clip::ContactPoint::kPelvis)], 0.0f);
  EXPECT_EQ(c1[static_cast<int>(clip::ContactPoint::kLeftAnkle)], 1.0f);
  const ContactConsistency after = MeasureContactConsistency(clip, *scene);
  EXPECT_EQ(after.labels, 6u);
  EXPECT_TRUE(after.Passes());
  EXPECT_EQ(ConfirmContacts(*scene, &clip), 0u);
}

}  // namespace
}  // namespace samp::studio
