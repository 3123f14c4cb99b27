#include "core/clip/clip.h"

#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::clip {
namespace {

using skeleton::GlobalPose;
using skeleton::Pose;
using skeleton::Skeleton;
using testing::HasSubstr;

// A short clip of a real body: a yawing, bending skeleton, with and without
// a target, labels varying per frame.
Clip MakeClip(int frames) {
  skeleton::Proportions p;
  p.height = 1.68f;
  p.arm_ratio = 1.05f;
  const Skeleton sk = *Skeleton::Create(p);
  Clip clip;
  clip.proportions = p;
  clip.sequence_id = "walk-to-chair-seed-42";
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < frames; ++i) {
    Pose pose = Pose::Rest(sk);
    pose.root_position += Vec3(0.03f * i, 0.0f, 0.02f * i);
    pose.local_rotations[0] = Quat(Eigen::AngleAxisf(0.05f * i, Vec3::UnitY()));
    pose.local_rotations[skeleton::Index(skeleton::Joint::kLeftKnee)] =
        Quat(Eigen::AngleAxisf(0.5f * u(rng), Vec3::UnitX()));
    Frame f;
    f.joints = skeleton::ForwardKinematics(sk, pose);
    f.root = skeleton::RootFrame(f.joints, 0.0f);
    for (float& a : f.actions) a = u(rng);
    for (float& c : f.contacts) c = u(rng);
    f.goal.position = Vec3(1.0f + i, 0.0f, 2.0f);
    f.goal.forward = Vec3(u(rng) - 0.5f, 0.0f, 1.0f).normalized();
    for (float& a : f.goal.action) a = u(rng);
    if (i % 2 == 1) {
      TargetObject t;
      t.id = "chair_" + std::to_string(i % 3);
      t.transform = geometry::YawTranslation(0.3f * i, Vec3(2.0f, 0.0f, 3.0f));
      f.target = t;
    }
    clip.frames.push_back(f);
  }
  return clip;
}

void ExpectSameClip(const Clip& a, const Clip& b) {
  EXPECT_EQ(a.sequence_id, b.sequence_id);
  EXPECT_EQ(a.frame_rate, b.frame_rate);
  EXPECT_EQ(a.proportions.height, b.proportions.height);
  EXPECT_EQ(a.proportions.arm_ratio, b.proportions.arm_ratio);
  EXPECT_EQ(a.proportions.hip_width_ratio, b.proportions.hip_width_ratio);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const Frame& x = a.frames[i];
    const Frame& y = b.frames[i];
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      EXPECT_EQ(x.joints.positions[j], y.joints.positions[j]);
      EXPECT_LT(x.joints.rotations[j].angularDistance(y.joints.rotations[j]), 1e-5f);
    }
    EXPECT_TRUE(x.root.matrix().isApprox(y.root.matrix(), 1e-6f));
    EXPECT_EQ(x.actions, y.actions);
    EXPECT_EQ(x.contacts, y.contacts);
    EXPECT_EQ(x.goal.position, y.goal.position);
    EXPECT_EQ(x.goal.forward, y.goal.forward);
    EXPECT_EQ(x.goal.action, y.goal.action);
    ASSERT_EQ(x.target.has_value(), y.target.has_value()) << i;
    if (x.target) {
      EXPECT_EQ(x.target->id, y.target->id);
      EXPECT_TRUE(x.target->transform.matrix().isApprox(y.target->transform.matrix(), 1e-6f));
    }
  }
}

TEST(ClipFormatTest, RoundTripsThroughBytes) {
  const Clip clip = MakeClip(12);
  absl::StatusOr<std::string> bytes = WriteClip(clip);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  EXPECT_EQ(bytes->substr(0, 8), "SAMPCLIP");
  absl::StatusOr<Clip> back = ReadClip(*bytes);
  ASSERT_TRUE(back.ok()) << back.status();
  ExpectSameClip(clip, *back);
  // The format is deterministic.
  EXPECT_TRUE(*WriteClip(clip) == *bytes);
}

TEST(ClipFormatTest, RoundTripsAnEmptyClipAndAFile) {
  Clip empty;
  absl::StatusOr<std::string> bytes = WriteClip(empty);
  ASSERT_TRUE(bytes.ok());
  absl::StatusOr<Clip> back = ReadClip(*bytes);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_TRUE(back->frames.empty());
  EXPECT_EQ(back->frame_rate, 30.0f);

  const Clip clip = MakeClip(5);
  const std::string path = testing::TempDir() + "/clip_test.sampclip";
  ASSERT_TRUE(WriteClipFile(clip, path).ok());
  absl::StatusOr<Clip> from_file = ReadClipFile(path);
  ASSERT_TRUE(from_file.ok()) << from_file.status();
  ExpectSameClip(clip, *from_file);
  std::remove(path.c_str());
  absl::StatusOr<Clip> missing = ReadClipFile(path);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
}

TEST(ClipFormatTest, HeaderLayoutIsAsDocumented) {
  Clip clip = MakeClip(2);
  const std::string bytes = *WriteClip(clip);
  uint32_t version;
  std::memcpy(&version, bytes.data() + 8, 4);
  EXPECT_EQ(version, 1u);
  float rate;
  std::memcpy(&rate, bytes.data() + 12, 4);
  EXPECT_EQ(rate, 30.0f);
  float height;
  std::memcpy(&height, bytes.data() + 16, 4);
  EXPECT_EQ(height, 1.68f);
  uint32_t frames;
  std::memcpy(&frames, bytes.data() + 40, 4);
  EXPECT_EQ(frames, 2u);
  const size_t id_len =
      static_cast<unsigned char>(bytes[44]) | (static_cast<unsigned char>(bytes[45]) << 8);
  EXPECT_EQ(bytes.substr(46, id_len), clip.sequence_id);
  // Frame 0 has no target (729 bytes), frame 1 one with a 7-byte id
  // (729 + 2 + 7 + 28), then the 4-byte CRC.
  EXPECT_EQ(bytes.size(), 46 + id_len + 729 + (729 + 2 + 7 + 28) + 4);
}

TEST(ClipFormatTest, EveryTruncationIsAnError) {
  const std::string bytes = *WriteClip(MakeClip(3));
  for (size_t n = 0; n < bytes.size(); ++n) {
    absl::StatusOr<Clip> r = ReadClip(std::string_view(bytes).substr(0, n));
    EXPECT_FALSE(r.ok()) << n;
  }
  EXPECT_FALSE(ReadClip(bytes + "x").ok());
}

TEST(ClipFormatTest, CorruptionIsDetected) {
  const std::string bytes = *WriteClip(MakeClip(3));
  std::mt19937 rng(9);
  for (int trial = 0; trial < 300; ++trial) {
    std::string bad = bytes;
    const size_t at = rng() % bad.size();
    bad[at] = static_cast<char>(bad[at] ^ (1 + rng() % 255));
    EXPECT_FALSE(ReadClip(bad).ok()) << at;
  }
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_THAT(std::string(ReadClip(magic).status().message()), HasSubstr("SAMPCLIP"));
}

// Re-seals a modified body with a valid CRC-32 so that the field checks, not
// the checksum, must catch the damage.
std::string Reseal(std::string body) {
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : body) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc & 1u) ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
  }
  crc ^= 0xFFFFFFFFu;
  for (int i = 0; i < 4; ++i) body.push_back(static_cast<char>((crc >> (8 * i)) & 0xFF));
  return body;
}

TEST(ClipFormatTest, ResealedBadFieldsAreRejectedByName) {
  const std::string bytes = *WriteClip(MakeClip(1));
  std::string body = bytes.substr(0, bytes.size() - 4);
  EXPECT_TRUE(ReadClip(Reseal(body)).ok());

  // A huge frame count must not allocate: it is checked against the bytes.
  std::string huge = body;
  const uint32_t count = 100000;
  std::memcpy(&huge[40], &count, 4);
  absl::StatusOr<Clip> r = ReadClip(Reseal(huge));
  EXPECT_EQ(r.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(std::string(r.status().message()), HasSubstr("clip.frames"));

  std::string too_many = body;
  const uint32_t way_too_many = 0xFFFFFFFFu;
  std::memcpy(&too_many[40], &way_too_many, 4);
  EXPECT_THAT(std::string(ReadClip(Reseal(too_many)).status().message()),
              HasSubstr("clip.frame_count"));

  std::string bad_height = body;
  const float h = 3.0f;
  std::memcpy(&bad_height[16], &h, 4);
  EXPECT_THAT(std::string(ReadClip(Reseal(bad_height)).status().message()),
              HasSubstr("proportions.height"));

  // The first joint's rotation w (after its 3 position floats) of frame 0.
  const size_t frame0 = 46 + 21;  // "walk-to-chair-seed-42" is 21 bytes
  std::string bad_rotation = body;
  const float w = 2.0f;
  std::memcpy(&bad_rotation[frame0 + 12], &w, 4);
  EXPECT_THAT(std::string(ReadClip(Reseal(bad_rotation)).status().message()),
              HasSubstr("clip.frames[0].joints.pelvis.rotation"));

  std::string bad_contact = body;
  const float c = 1.5f;
  std::memcpy(&bad_contact[frame0 + 4 * (22 * 7 + 7 + 5 + 3)], &c, 4);
  EXPECT_THAT(std::string(ReadClip(Reseal(bad_contact)).status().message()),
              HasSubstr("clip.frames[0].contacts[3]"));

  std::string bad_flag = body;
  bad_flag[frame0 + 728] = 7;
  EXPECT_THAT(std::string(ReadClip(Reseal(bad_flag)).status().message()), HasSubstr("has_target"));
}

TEST(ClipValidationTest, WriterRejectsBadClipsNamingTheField) {
  Clip clip = MakeClip(2);
  clip.frames[1].actions[2] = -0.1f;
  EXPECT_THAT(std::string(WriteClip(clip).status().message()),
              HasSubstr("clip.frames[1].actions[2]"));
  clip = MakeClip(2);
  clip.frame_rate = 0.0f;
  EXPECT_THAT(std::string(WriteClip(clip).status().message()), HasSubstr("clip.frame_rate"));
  clip = MakeClip(2);
  clip.sequence_id = std::string(300, 'a');
  EXPECT_THAT(std::string(WriteClip(clip).status().message()), HasSubstr("clip.sequence_id"));
  clip = MakeClip(2);
  clip.frames[1].target->id.clear();
  EXPECT_THAT(std::string(WriteClip(clip).status().message()),
              HasSubstr("clip.frames[1].target.id"));
  clip = MakeClip(2);
  clip.frames[0].goal.forward = Vec3::Zero();
  EXPECT_THAT(std::string(WriteClip(clip).status().message()),
              HasSubstr("clip.frames[0].goal.forward"));
  clip = MakeClip(2);
  clip.frames[0].joints.positions[3].x() = std::nanf("");
  EXPECT_THAT(std::string(WriteClip(clip).status().message()),
              HasSubstr("clip.frames[0].joints.left_ankle.position"));
  clip = MakeClip(2);
  clip.frames[0].root.linear() *= 2.0f;
  EXPECT_THAT(std::string(WriteClip(clip).status().message()), HasSubstr("clip.frames[0].root"));
}

TEST(ClipTest, ContactPointsAreMethodOrder) {
  EXPECT_EQ(JointOf(ContactPoint::kPelvis), skeleton::Joint::kPelvis);
  EXPECT_EQ(JointOf(ContactPoint::kRightWrist), skeleton::Joint::kRightWrist);
  EXPECT_EQ(JointOf(ContactPoint::kLeftWrist), skeleton::Joint::kLeftWrist);
  EXPECT_EQ(JointOf(ContactPoint::kRightAnkle), skeleton::Joint::kRightAnkle);
  EXPECT_EQ(JointOf(ContactPoint::kLeftAnkle), skeleton::Joint::kLeftAnkle);
}

}  // namespace
}  // namespace samp::clip
