#include "core/bvh/retarget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/bvh/bvh.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::bvh {
namespace {

using skeleton::Index;
using skeleton::Joint;
using ::testing::HasSubstr;

float Length(const skeleton::GlobalPose& g, Joint a, Joint b) {
  return (g.positions[Index(a)] - g.positions[Index(b)]).norm();
}

class CmuImportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    absl::StatusOr<Bvh> bvh = ReadBvhFile(SAMP_CMU_01_01_BVH);
    ASSERT_TRUE(bvh.ok()) << bvh.status();
    source_ = new Bvh(*std::move(bvh));
    absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create();
    ASSERT_TRUE(s.ok()) << s.status();
    skeleton_ = new skeleton::Skeleton(*s);
    absl::StatusOr<RetargetedMotion> motion =
        Retarget(*source_, CmuMapping(), *skeleton_, CmuRetargetOptions());
    ASSERT_TRUE(motion.ok()) << motion.status();
    motion_ = new RetargetedMotion(*std::move(motion));
  }
  static Bvh* source_;
  static skeleton::Skeleton* skeleton_;
  static RetargetedMotion* motion_;
};
Bvh* CmuImportTest::source_ = nullptr;
skeleton::Skeleton* CmuImportTest::skeleton_ = nullptr;
RetargetedMotion* CmuImportTest::motion_ = nullptr;

TEST_F(CmuImportTest, FindsASourceJointForEveryJoint) {
  ASSERT_EQ(source_->joints.size(), 31u);
  EXPECT_EQ(source_->joints[motion_->source_joint[Index(Joint::kPelvis)]].name, "Hips");
  EXPECT_EQ(source_->joints[motion_->source_joint[Index(Joint::kLeftKnee)]].name, "LeftLeg");
  EXPECT_EQ(source_->joints[motion_->source_joint[Index(Joint::kRightWrist)]].name, "RightHand");
  EXPECT_EQ(source_->joints[motion_->source_joint[Index(Joint::kHead)]].name, "Head");
  for (int j = 0; j < skeleton::kJointCount; ++j) EXPECT_GE(motion_->source_joint[j], 0);
}

TEST_F(CmuImportTest, ResamplesTo30FramesPerSecond) {
  EXPECT_EQ(source_->num_frames, 2752);
  EXPECT_EQ(motion_->frame_rate, 30.0);
  // Frame 0 (cgspeed's T-pose) is skipped; frames 1..2751 span 2750/120 s:
  // 688 frames at 30 fps.
  EXPECT_EQ(motion_->frames.size(), 688u);
  EXPECT_EQ(motion_->poses.size(), 688u);
  // Frame k is source frame 1 + 4k.
  const BvhGlobalPose source = EvaluateFrame(*source_, 401);
  EXPECT_LT((motion_->frames[100].positions[0] - 0.056444f * source.positions[0]).norm(), 1e-4);
}

TEST_F(CmuImportTest, PelvisHeightAndBoneLengthsAreAnAdults) {
  const skeleton::GlobalPose& g = motion_->frames[0];
  const float pelvis = g.positions[Index(Joint::kPelvis)].y();
  EXPECT_GT(pelvis, 0.8f);
  EXPECT_LT(pelvis, 1.1f);
  const float thigh = Length(g, Joint::kLeftHip, Joint::kLeftKnee);
  const float shin = Length(g, Joint::kLeftKnee, Joint::kLeftAnkle);
  const float upper_arm = Length(g, Joint::kLeftShoulder, Joint::kLeftElbow);
  const float forearm = Length(g, Joint::kLeftElbow, Joint::kLeftWrist);
  const float hips = Length(g, Joint::kLeftHip, Joint::kRightHip);
  EXPECT_GT(thigh, 0.35f);
  EXPECT_LT(thigh, 0.50f);
  EXPECT_GT(shin, 0.35f);
  EXPECT_LT(shin, 0.50f);
  EXPECT_GT(upper_arm, 0.22f);
  EXPECT_LT(upper_arm, 0.35f);
  EXPECT_GT(forearm, 0.18f);
  EXPECT_LT(forearm, 0.32f);
  std::printf("pelvis %.3f m, thigh %.3f, shin %.3f, upper arm %.3f, forearm %.3f, hips %.3f\n",
              pelvis, thigh, shin, upper_arm, forearm, hips);
  EXPECT_GT(hips, 0.12f);
  EXPECT_LT(hips, 0.30f);
  // Rigid bones: the same lengths in every frame.
  for (const skeleton::GlobalPose& f : motion_->frames) {
    EXPECT_NEAR(Length(f, Joint::kLeftHip, Joint::kLeftKnee), thigh, 1e-4);
    EXPECT_NEAR(Length(f, Joint::kRightElbow, Joint::kRightWrist),
                Length(g, Joint::kRightElbow, Joint::kRightWrist), 1e-4);
  }
}

TEST_F(CmuImportTest, FeetStayNearTheFloor) {
  float lowest = 1e9f;
  int frames_with_a_foot_down = 0;
  for (const skeleton::GlobalPose& f : motion_->frames) {
    float low = 1e9f;
    for (Joint j : {Joint::kLeftAnkle, Joint::kLeftFoot, Joint::kRightAnkle, Joint::kRightFoot}) {
      low = std::min(low, f.positions[Index(j)].y());
    }
    lowest = std::min(lowest, low);
    if (low < 0.15f) ++frames_with_a_foot_down;
  }
  std::printf("lowest foot joint %.3f m, frames with a foot below 0.15 m: %d of %zu\n", lowest,
              frames_with_a_foot_down, motion_->frames.size());
  EXPECT_GT(lowest, -0.05f);
  EXPECT_LT(lowest, 0.08f);
  // 01_01 is a sequence of forward jumps: most frames, not all, touch down.
  EXPECT_GT(frames_with_a_foot_down, static_cast<int>(0.6 * motion_->frames.size()));
}

TEST_F(CmuImportTest, RotationsTurnOurRestBonesOntoTheMocapBones) {
  // For limb joints the rotation comes from the joint that moves the bone,
  // so our rest bone direction turned by it must point along the bone.
  const std::pair<Joint, Joint> bones[] = {{Joint::kLeftHip, Joint::kLeftKnee},
                                           {Joint::kLeftKnee, Joint::kLeftAnkle},
                                           {Joint::kRightHip, Joint::kRightKnee},
                                           {Joint::kRightAnkle, Joint::kRightFoot},
                                           {Joint::kLeftShoulder, Joint::kLeftElbow},
                                           {Joint::kLeftElbow, Joint::kLeftWrist},
                                           {Joint::kRightShoulder, Joint::kRightElbow},
                                           {Joint::kSpine1, Joint::kSpine2},
                                           {Joint::kNeck, Joint::kHead}};
  for (size_t k = 0; k < motion_->frames.size(); k += 37) {
    const skeleton::GlobalPose& g = motion_->frames[k];
    for (const auto& [a, b] : bones) {
      const geometry::Vec3 rest =
          (skeleton_->RestPosition(b) - skeleton_->RestPosition(a)).normalized();
      const geometry::Vec3 actual = (g.positions[Index(b)] - g.positions[Index(a)]).normalized();
      EXPECT_GT((g.rotations[Index(a)] * rest).dot(actual), std::cos(0.5 * M_PI / 180))
          << "frame " << k << " joint " << skeleton::JointName(a);
    }
  }
}

TEST_F(CmuImportTest, LocalPosesReproduceTheGlobalRotations) {
  const skeleton::GlobalPose fk = skeleton::ForwardKinematics(*skeleton_, motion_->poses[300]);
  for (int j = 0; j < skeleton::kJointCount; ++j) {
    EXPECT_GT(std::abs(fk.rotations[j].dot(motion_->frames[300].rotations[j])), 1 - 1e-5) << j;
  }
  EXPECT_LT((fk.positions[0] - motion_->frames[300].positions[0]).norm(), 1e-5);
}

TEST(CmuImportOtherClipTest, MapsAndResamples0103) {
  // 01_03 sits next to 01_01 in the same Debian package.
  std::string path = SAMP_CMU_01_01_BVH;
  path.replace(path.rfind("01_01"), 5, "01_03");
  absl::StatusOr<Bvh> bvh = ReadBvhFile(path);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create();
  ASSERT_TRUE(s.ok());
  absl::StatusOr<RetargetedMotion> motion = Retarget(*bvh, CmuMapping(), *s, CmuRetargetOptions());
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ(bvh->num_frames, 4511);
  EXPECT_EQ(motion->frames.size(), 1128u);  // frames 1..4510: 4509 / 4 + 1
  const float pelvis = motion->frames[0].positions[Index(Joint::kPelvis)].y();
  EXPECT_GT(pelvis, 0.8f);
  EXPECT_LT(pelvis, 1.1f);
}

// The same motion in a Z-up world facing -Y: every offset and position turned
// by ToYUp(kZ)^-1 and every joint rotation conjugated by it.
Bvh ToZUp(const Bvh& y_up) {
  const Eigen::Matrix3f back = geometry::ToYUp(geometry::UpAxis::kZ).transpose();
  const geometry::Quat back_q(back);
  Bvh z_up = y_up;
  for (BvhJoint& j : z_up.joints) {
    j.offset = back * j.offset;
    if (j.end_site) *j.end_site = back * *j.end_site;
  }
  for (int f = 0; f < z_up.num_frames; ++f) {
    int channel = 0;
    for (const BvhJoint& j : z_up.joints) {
      std::vector<Channel> rotation_order;
      std::vector<float> angles;
      std::vector<int> rotation_index;
      geometry::Vec3 position = geometry::Vec3::Zero();
      std::vector<int> position_index(3, -1);
      for (Channel c : j.channels) {
        const int i = f * z_up.NumChannels() + channel++;
        const int axis = static_cast<int>(c) % 3;
        if (c <= Channel::kZposition) {
          position[axis] = z_up.motion[i];
          position_index[axis] = i;
        } else {
          rotation_order.push_back(c);
          angles.push_back(z_up.motion[i]);
          rotation_index.push_back(i);
        }
      }
      if (position_index[0] >= 0) {
        const geometry::Vec3 turned = back * position;
        for (int a = 0; a < 3; ++a) z_up.motion[position_index[a]] = turned[a];
      }
      if (rotation_order.size() == 3) {
        const geometry::Quat r = back_q * EulerToQuat(rotation_order, angles) * back_q.conjugate();
        const std::vector<float> turned = QuatToEuler(rotation_order, r);
        for (int a = 0; a < 3; ++a) z_up.motion[rotation_index[a]] = turned[a];
      }
    }
  }
  return z_up;
}

TEST_F(CmuImportTest, ConvertsAZUpSourceToOurAxes) {
  const Bvh z_up = ToZUp(*source_);
  RetargetOptions options = CmuRetargetOptions();
  options.up_axis = geometry::UpAxis::kZ;
  absl::StatusOr<RetargetedMotion> motion = Retarget(z_up, CmuMapping(), *skeleton_, options);
  ASSERT_TRUE(motion.ok()) << motion.status();
  ASSERT_EQ(motion->frames.size(), motion_->frames.size());
  // Read as if it were Y up, the same file puts the body elsewhere: the
  // option is what makes the difference.
  absl::StatusOr<RetargetedMotion> unconverted =
      Retarget(z_up, CmuMapping(), *skeleton_, CmuRetargetOptions());
  ASSERT_TRUE(unconverted.ok());
  EXPECT_GT((unconverted->frames[0].positions[Index(Joint::kHead)] -
             motion_->frames[0].positions[Index(Joint::kHead)])
                .norm(),
            0.5f);
  for (size_t k = 0; k < motion->frames.size(); k += 7) {
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      EXPECT_LT((motion->frames[k].positions[j] - motion_->frames[k].positions[j]).norm(), 1e-4)
          << k << " " << j;
      EXPECT_LT(motion->frames[k].rotations[j].angularDistance(motion_->frames[k].rotations[j]),
                1e-3)
          << k << " " << j;
    }
  }
}

TEST(RetargetTest, NamesTheMissingSourceJoint) {
  absl::StatusOr<Bvh> bvh = ParseBvh(
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 17 0\n");
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create();
  ASSERT_TRUE(s.ok());
  absl::StatusOr<RetargetedMotion> motion = Retarget(*bvh, CmuMapping(), *s);
  EXPECT_EQ(motion.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(motion.status().message(), HasSubstr("left_hip: BVH joint \"LeftUpLeg\""));
}

TEST(RetargetTest, RejectsBadOptions) {
  absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create();
  ASSERT_TRUE(s.ok());
  Bvh empty;
  RetargetOptions options;
  options.metres_per_unit = 0.0f;
  EXPECT_THAT(Retarget(empty, CmuMapping(), *s, options).status().message(),
              HasSubstr("metres_per_unit"));
  options = {};
  options.frame_rate = 0.0;
  EXPECT_THAT(Retarget(empty, CmuMapping(), *s, options).status().message(),
              HasSubstr("frame_rate"));
  absl::StatusOr<Bvh> one_frame = ParseBvh(
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Yposition\n"
      "End Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n17\n");
  ASSERT_TRUE(one_frame.ok()) << one_frame.status();
  options = CmuRetargetOptions();
  EXPECT_THAT(Retarget(*one_frame, CmuMapping(), *s, options).status().message(),
              HasSubstr("options.first_frame"));
  options = {};
  options.frame_rate = 0.0;
  EXPECT_THAT(Retarget(empty, CmuMapping(), *s, options).status().message(),
              HasSubstr("frame_rate"));
}

}  // namespace
}  // namespace samp::bvh
