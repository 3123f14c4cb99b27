#include "core/bvh/bvh.h"

#include <cmath>
#include <random>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::bvh {
namespace {

using ::testing::HasSubstr;

// A root with position channels, one child in another rotation order and a
// leaf with an End Site; two frames.
constexpr char kSmall[] = R"(HIERARCHY
ROOT Hips
{
	OFFSET 0 0 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
	JOINT Chest
	{
		OFFSET 0 10 0
		CHANNELS 3 Xrotation Zrotation Yrotation
		End Site
		{
			OFFSET 0 5 0
		}
	}
	JOINT Leg
	{
		OFFSET 2 -1 0
		CHANNELS 3 Zrotation Xrotation Yrotation
		End Site
		{
			OFFSET 0 -8 0
		}
	}
}
MOTION
Frames: 2
Frame Time: .0083333
1 2 3 0 0 0 0 0 0 0 0 0
1 2 3 90 0 0 0 0 90 0 0 0
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void ExpectInvalid(const std::string& text, const std::string& message_part) {
  absl::StatusOr<Bvh> bvh = ParseBvh(text);
  ASSERT_FALSE(bvh.ok()) << "accepted: " << message_part;
  EXPECT_EQ(bvh.status().code(), absl::StatusCode::kInvalidArgument) << bvh.status();
  EXPECT_THAT(bvh.status().message(), HasSubstr(message_part));
}

TEST(ParseBvhTest, ReadsHierarchyChannelsAndMotion) {
  absl::StatusOr<Bvh> bvh = ParseBvh(kSmall);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  ASSERT_EQ(bvh->joints.size(), 3u);
  EXPECT_EQ(bvh->joints[0].name, "Hips");
  EXPECT_EQ(bvh->joints[1].parent, 0);
  EXPECT_EQ(bvh->joints[2].parent, 0);
  EXPECT_EQ(bvh->joints[2].offset, geometry::Vec3(2, -1, 0));
  ASSERT_TRUE(bvh->joints[1].end_site.has_value());
  EXPECT_EQ(*bvh->joints[1].end_site, geometry::Vec3(0, 5, 0));
  EXPECT_EQ(bvh->joints[1].channels,
            (std::vector<Channel>{Channel::kXrotation, Channel::kZrotation, Channel::kYrotation}));
  EXPECT_EQ(bvh->NumChannels(), 12);
  EXPECT_EQ(bvh->num_frames, 2);
  EXPECT_NEAR(bvh->frame_time, 0.0083333, 1e-9);
  EXPECT_EQ(bvh->Value(1, 3), 90.0f);
  EXPECT_EQ(bvh->FindJoint("Leg"), 2);
  EXPECT_EQ(bvh->FindJoint("Arm"), -1);
}

TEST(ParseBvhTest, AcceptsCrLfLineEndings) {
  std::string text = kSmall;
  std::string crlf;
  for (char c : text) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  EXPECT_TRUE(ParseBvh(crlf).ok());
}

TEST(ParseBvhTest, RejectsEmptyInput) { ExpectInvalid("", "line 1: expected \"HIERARCHY\""); }

TEST(ParseBvhTest, RejectsMissingRoot) {
  ExpectInvalid(Replace(kSmall, "ROOT Hips", "JOINT Hips"), "line 2: expected \"ROOT\"");
}

TEST(ParseBvhTest, RejectsNonNumericOffsetWithLineNumber) {
  ExpectInvalid(Replace(kSmall, "OFFSET 2 -1 0", "OFFSET 2 x 0"), "line 17: OFFSET component");
}

TEST(ParseBvhTest, RejectsNonFiniteOffset) {
  ExpectInvalid(Replace(kSmall, "OFFSET 0 10 0", "OFFSET 0 nan 0"), "not a finite number");
  ExpectInvalid(Replace(kSmall, "OFFSET 0 10 0", "OFFSET 0 inf 0"), "not a finite number");
}

TEST(ParseBvhTest, RejectsUnknownChannel) {
  ExpectInvalid(Replace(kSmall, "Xrotation Zrotation Yrotation", "Xrotation Wrotation Yrotation"),
                "line 9: unknown channel \"Wrotation\"");
}

TEST(ParseBvhTest, RejectsRepeatedChannel) {
  ExpectInvalid(Replace(kSmall, "Xrotation Zrotation Yrotation", "Xrotation Zrotation Xrotation"),
                "repeated");
}

TEST(ParseBvhTest, RejectsTooManyChannels) {
  ExpectInvalid(Replace(kSmall, "CHANNELS 3 Xrotation", "CHANNELS 7 Xrotation"), "exceeds");
}

TEST(ParseBvhTest, RejectsNegativeChannelCount) {
  ExpectInvalid(Replace(kSmall, "CHANNELS 3 Xrotation", "CHANNELS -1 Xrotation"),
                "non-negative integer");
}

TEST(ParseBvhTest, RejectsUnbalancedBraces) {
  ExpectInvalid(Replace(kSmall, "}\nMOTION", "MOTION"), "expected JOINT, End Site");
  ExpectInvalid(Replace(kSmall, "}\nMOTION", "}\n}\nMOTION"), "expected \"MOTION\"");
}

TEST(ParseBvhTest, RejectsTruncatedHierarchy) {
  std::string text = kSmall;
  ExpectInvalid(text.substr(0, text.find("JOINT Leg")), "end of file");
}

TEST(ParseBvhTest, RejectsSecondRoot) {
  std::string text = kSmall;
  text = Replace(text, "MOTION", "ROOT Other\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION");
  ExpectInvalid(text, "more than one ROOT");
}

TEST(ParseBvhTest, RejectsEndSiteWithChildren) {
  std::string text =
      Replace(kSmall, "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n",
              "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n"
              "\t\tJOINT Neck\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t\tCHANNELS 0\n\t\t}\n");
  ExpectInvalid(text, "both an End Site and child joints");
}

TEST(ParseBvhTest, RejectsFrameWithTooFewValues) {
  ExpectInvalid(Replace(kSmall, "1 2 3 90 0 0 0 0 90 0 0 0", "1 2 3 90 0 0 0 0 90 0 0"),
                "line 29: frame 1 has 11 values, expected 12");
}

TEST(ParseBvhTest, RejectsFrameWithTooManyValues) {
  ExpectInvalid(Replace(kSmall, "1 2 3 90 0 0 0 0 90 0 0 0", "1 2 3 90 0 0 0 0 90 0 0 0 7"),
                "frame 1 has more than 12 values");
}

TEST(ParseBvhTest, RejectsFewerFramesThanDeclared) {
  ExpectInvalid(Replace(kSmall, "Frames: 2", "Frames: 3"), "file ends after 2 frames");
}

TEST(ParseBvhTest, RejectsMoreFramesThanDeclared) {
  ExpectInvalid(Replace(kSmall, "Frames: 2", "Frames: 1"), "more motion lines than Frames");
}

TEST(ParseBvhTest, RejectsBadFrameTime) {
  ExpectInvalid(Replace(kSmall, "Frame Time: .0083333", "Frame Time: 0"), "Frame Time");
  ExpectInvalid(Replace(kSmall, "Frame Time: .0083333", "Frame Time: -1"), "Frame Time");
  ExpectInvalid(Replace(kSmall, "Frame Time: .0083333", "Frame Time: nan"), "Frame Time");
}

TEST(ParseBvhTest, RejectsNonNumericMotionValue) {
  ExpectInvalid(Replace(kSmall, "1 2 3 90", "1 2 3 9O"), "line 29: channel value");
}

TEST(ParseBvhTest, RejectsFrameCountOverLimitBeforeAllocating) {
  BvhLimits limits;
  limits.max_frames = 1;
  absl::StatusOr<Bvh> bvh = ParseBvh(kSmall, limits);
  EXPECT_EQ(bvh.status().code(), absl::StatusCode::kResourceExhausted);
  // A huge declared count fails on max_values without reserving memory.
  bvh = ParseBvh(Replace(kSmall, "Frames: 2", "Frames: 999999999"));
  EXPECT_EQ(bvh.status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(ParseBvhTest, RejectsJointCountOverLimit) {
  BvhLimits limits;
  limits.max_joints = 2;
  EXPECT_EQ(ParseBvh(kSmall, limits).status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(ParseBvhTest, SurvivesDeepNestingWithoutRecursion) {
  std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  const int depth = 1000;
  for (int i = 0; i < depth; ++i)
    text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  for (int i = 0; i <= depth; ++i) text += "}\n";
  text += "MOTION\nFrames: 1\nFrame Time: 0.1\n\n";
  // Zero channels: a frame line would be empty, so a frame count of 1 with no
  // values cannot be expressed; expect the declared-count error, not a crash.
  absl::StatusOr<Bvh> bvh = ParseBvh(text);
  EXPECT_FALSE(bvh.ok());
  text.replace(text.find("Frames: 1"), 9, "Frames: 0");
  bvh = ParseBvh(text);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  EXPECT_EQ(bvh->joints.size(), static_cast<size_t>(depth + 1));
}

TEST(ParseBvhTest, NeverCrashesOnTruncationsAndByteFlips) {
  const std::string text = kSmall;
  for (size_t n = 0; n < text.size(); ++n) {
    absl::StatusOr<Bvh> bvh = ParseBvh(text.substr(0, n));
    if (bvh.ok()) {
      EXPECT_TRUE(ValidateBvh(*bvh).ok());
    }
  }
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string mutated = text;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int i = 0; i < flips; ++i) mutated[rng() % mutated.size()] = static_cast<char>(rng());
    absl::StatusOr<Bvh> bvh = ParseBvh(mutated);
    if (bvh.ok()) {
      EXPECT_TRUE(ValidateBvh(*bvh).ok());
      for (int f = 0; f < bvh->num_frames; ++f) EvaluateFrame(*bvh, f);
    }
  }
}

TEST(WriteBvhTest, RoundTripsExactly) {
  absl::StatusOr<Bvh> bvh = ParseBvh(kSmall);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  bvh->motion[5] = 0.1f;  // a value with no short decimal form
  absl::StatusOr<std::string> text = WriteBvh(*bvh);
  ASSERT_TRUE(text.ok()) << text.status();
  absl::StatusOr<Bvh> back = ParseBvh(*text);
  ASSERT_TRUE(back.ok()) << back.status() << "\n" << *text;
  ASSERT_EQ(back->joints.size(), bvh->joints.size());
  for (size_t i = 0; i < bvh->joints.size(); ++i) {
    EXPECT_EQ(back->joints[i].name, bvh->joints[i].name);
    EXPECT_EQ(back->joints[i].parent, bvh->joints[i].parent);
    EXPECT_EQ(back->joints[i].offset, bvh->joints[i].offset);
    EXPECT_EQ(back->joints[i].channels, bvh->joints[i].channels);
    EXPECT_EQ(back->joints[i].end_site, bvh->joints[i].end_site);
  }
  EXPECT_EQ(back->num_frames, bvh->num_frames);
  EXPECT_EQ(back->frame_time, bvh->frame_time);
  EXPECT_EQ(back->motion, bvh->motion);
  // Writing the re-read file gives the same bytes.
  EXPECT_EQ(*WriteBvh(*back), *text);
}

TEST(WriteBvhTest, RejectsInconsistentStructure) {
  Bvh bvh = *ParseBvh(kSmall);
  Bvh bad = bvh;
  bad.motion.pop_back();
  EXPECT_THAT(WriteBvh(bad).status().message(), HasSubstr("motion has"));
  bad = bvh;
  bad.joints[1].name = "has space";
  EXPECT_THAT(WriteBvh(bad).status().message(), HasSubstr("joints[1].name"));
  bad = bvh;
  bad.joints[2].parent = 2;
  EXPECT_THAT(WriteBvh(bad).status().message(), HasSubstr("joints[2].parent"));
  bad = bvh;
  bad.frame_time = 0;
  EXPECT_THAT(WriteBvh(bad).status().message(), HasSubstr("frame_time"));
}

TEST(EvaluateFrameTest, AppliesOffsetsPositionChannelsAndRotationOrder) {
  Bvh bvh = *ParseBvh(kSmall);
  BvhGlobalPose rest = EvaluateFrame(bvh, 0);
  EXPECT_TRUE(rest.positions[0].isApprox(geometry::Vec3(1, 2, 3)));
  EXPECT_TRUE(rest.positions[1].isApprox(geometry::Vec3(1, 12, 3)));
  EXPECT_TRUE(rest.positions[2].isApprox(geometry::Vec3(3, 1, 3)));
  // Frame 1: root Zrotation 90 turns the chest offset (0,10,0) to (-10,0,0)
  // and the leg offset (2,-1,0) to (1,2,0).
  BvhGlobalPose pose = EvaluateFrame(bvh, 1);
  EXPECT_LT((pose.positions[1] - geometry::Vec3(-9, 2, 3)).norm(), 1e-5);
  EXPECT_LT((pose.positions[2] - geometry::Vec3(2, 4, 3)).norm(), 1e-5);
  // Chest: Yrotation 90 in its own frame after the root's Rz(90), so its x
  // axis goes to Rz(90) Ry(90) x = -z (the other order would give +y).
  geometry::Vec3 x_axis = pose.rotations[1] * geometry::Vec3::UnitX();
  EXPECT_LT((x_axis - geometry::Vec3(0, 0, -1)).norm(), 1e-5);
  BvhGlobalPose offsets_only = EvaluateRest(bvh);
  EXPECT_TRUE(offsets_only.positions[1].isApprox(geometry::Vec3(0, 10, 0)));
}

TEST(EulerTest, CompositionFollowsWrittenOrder) {
  const std::vector<Channel> zxy = {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  geometry::Quat q = EulerToQuat(zxy, {10, 20, 30});
  geometry::Quat expected =
      geometry::Quat(Eigen::AngleAxisf(10 * M_PI / 180, geometry::Vec3::UnitZ())) *
      geometry::Quat(Eigen::AngleAxisf(20 * M_PI / 180, geometry::Vec3::UnitX())) *
      geometry::Quat(Eigen::AngleAxisf(30 * M_PI / 180, geometry::Vec3::UnitY()));
  EXPECT_GT(std::abs(q.dot(expected)), 1 - 1e-6);
}

TEST(EulerTest, DecompositionRoundTripsForAllSixOrders) {
  using C = Channel;
  const std::vector<std::vector<Channel>> orders = {
      {C::kXrotation, C::kYrotation, C::kZrotation}, {C::kXrotation, C::kZrotation, C::kYrotation},
      {C::kYrotation, C::kXrotation, C::kZrotation}, {C::kYrotation, C::kZrotation, C::kXrotation},
      {C::kZrotation, C::kXrotation, C::kYrotation}, {C::kZrotation, C::kYrotation, C::kXrotation}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> angle(-179, 179);
  for (const auto& order : orders) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<float> e = {angle(rng), angle(rng) / 2, angle(rng)};
      if (trial == 0) e = {30, 90, -40};  // gimbal lock
      geometry::Quat q = EulerToQuat(order, e);
      std::vector<float> back = QuatToEuler(order, q);
      EXPECT_GE(back[1], -90.0f);
      EXPECT_LE(back[1], 90.0f);
      EXPECT_GT(std::abs(EulerToQuat(order, back).dot(q)), 1 - 1e-6) << trial;
    }
  }
}

}  // namespace
}  // namespace samp::bvh
