#include "core/model/feature_layout.h"

#include <set>
#include <string>

#include "absl/types/span.h"
#include "core/scene/interaction_grid.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::model {
namespace {

using L = FeatureLayout;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr char kPinnedIdentity[] =
    "samp-feature-layout/1;window=13x5frames@30fps,now=6,future=12;"
    "X=Y=647:pose@0=22x12[position(x,y,z),forward(x,y,z),up(x,y,z),velocity(x,y,z)],"
    "future_pose@264=22x3[position(x,y,z)],"
    "trajectory@330=13x9[position(x,z),direction(x,z),actions(idle,walk,run,sit,lie_down)],"
    "contacts@447=5x1[value],goal_trajectory@452=13x4[position(x,z),direction(x,z)],"
    "goal@504=13x11[position(x,y,z),forward(x,y,z),actions(idle,walk,run,sit,lie_down)];"
    "I=2048:interaction@0=512x4[centre(x,y,z),occupancy],cells=8^3(i,j,k;k fastest);"
    "goalnet=6:goalnet_goal@0=1x6[position(x,y,z),forward(x,y,z)];"
    "joints=pelvis,left_hip,left_knee,left_ankle,left_foot,right_hip,right_knee,right_ankle,right_"
    "foot,spine1,spine2,spine3,left_collar,left_shoulder,left_elbow,left_wrist,neck,head,right_"
    "collar,right_shoulder,right_elbow,right_wrist;"
    "actions=idle,walk,run,sit,lie_down;"
    "contacts=pelvis,right_wrist,left_wrist,right_ankle,left_ankle;"
    "frame=right-handed,+y-up,faces+z,metres";
constexpr uint64_t kPinnedHash = 0x573a36ea11d3c717ull;

TEST(FeatureLayoutTest, SlicesHaveTheSizesOfMethodMd) {
  EXPECT_EQ(L::kPose.size(), 264);
  EXPECT_EQ(L::kFuturePose.size(), 66);
  EXPECT_EQ(L::kTrajectory.size(), 117);
  EXPECT_EQ(L::kContactBlock.size(), 5);
  EXPECT_EQ(L::kGoalTrajectory.size(), 52);
  EXPECT_EQ(L::kGoal.size(), 143);
  EXPECT_EQ(L::kMotionSize, 647);
  EXPECT_EQ(L::kInteractionSize, 2048);
  EXPECT_EQ(L::kGridCells, 8 * 8 * 8);
  EXPECT_EQ(L::kGoalNetGoalSize, 6);
}

TEST(FeatureLayoutTest, SlicesAreContiguousInMethodMdOrder) {
  const std::array<std::string_view, 6> names = {"pose",     "future_pose",     "trajectory",
                                                 "contacts", "goal_trajectory", "goal"};
  int offset = 0;
  for (size_t i = 0; i < L::kMotionSlices.size(); ++i) {
    EXPECT_EQ(L::kMotionSlices[i].name, names[i]);
    EXPECT_EQ(L::kMotionSlices[i].offset, offset) << names[i];
    offset = L::kMotionSlices[i].end();
  }
  EXPECT_EQ(offset, L::kMotionSize);
}

TEST(FeatureLayoutTest, FieldIndicesAddressTheDocumentedFloats) {
  EXPECT_EQ(L::kPose.At(0, L::kPosePosition), 0);
  EXPECT_EQ(L::kPose.At(21, L::kPoseVelocity + 2), 263);
  EXPECT_EQ(L::kFuturePose.At(0), 264);
  EXPECT_EQ(L::kTrajectory.At(0), 330);
  EXPECT_EQ(L::kTrajectory.At(6, L::kTrajectoryActions), 330 + 6 * 9 + 4);
  EXPECT_EQ(L::kContactBlock.At(0), 447);
  EXPECT_EQ(L::kGoalTrajectory.At(0), 452);
  EXPECT_EQ(L::kGoal.At(0), 504);
  EXPECT_EQ(L::kGoal.At(12, L::kGoalActions + 4), 646);
  EXPECT_EQ(L::kInteraction.At(L::GridCell(7, 7, 7), L::kCellOccupancy), 2047);
  EXPECT_EQ(L::kWindowSamples * L::kFramesPerSample - L::kFramesPerSample, 2 * L::kFrameRate);
  EXPECT_FLOAT_EQ(L::kSampleSeconds, 1.0f / 6.0f);
}

// The identity is what files and weights carry: any change to it must be a
// deliberate version bump, so it is pinned here.
TEST(FeatureLayoutTest, IdentityIsStable) {
  EXPECT_EQ(LayoutIdentity(), kPinnedIdentity);
  EXPECT_EQ(LayoutHash(), kPinnedHash);
}

TEST(FeatureLayoutTest, IdentityNamesEverySliceAndOrder) {
  const std::string& id = LayoutIdentity();
  for (const Slice& s : L::kMotionSlices) EXPECT_THAT(id, HasSubstr(std::string(s.name) + "@"));
  EXPECT_THAT(id, StartsWith("samp-feature-layout/1;"));
  EXPECT_THAT(id, HasSubstr("actions=idle,walk,run,sit,lie_down"));
  EXPECT_THAT(id, HasSubstr("contacts=pelvis,right_wrist,left_wrist,right_ankle,left_ankle"));
  EXPECT_THAT(id, HasSubstr("joints=pelvis,left_hip,"));
}

TEST(FeatureLayoutTest, CheckLayoutAcceptsOnlyThisLayout) {
  EXPECT_TRUE(CheckLayoutIdentity(LayoutIdentity(), "w").ok());
  EXPECT_TRUE(CheckLayoutHash(LayoutHash(), "w").ok());
  std::string other = LayoutIdentity();
  other.replace(other.find("pose@0=22x12"), 12, "pose@0=22x13");
  const absl::Status s = CheckLayoutIdentity(other, "motionnet.safetensors");
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(s.message(), HasSubstr("motionnet.safetensors: feature layout mismatch"));
  const absl::Status h = CheckLayoutHash(LayoutHash() ^ 1, "data.bin");
  EXPECT_EQ(h.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(h.message(), HasSubstr("data.bin"));
}

TEST(FeatureLayoutTest, FindMotionSliceByName) {
  auto goal = FindMotionSlice("goal");
  ASSERT_TRUE(goal.ok());
  EXPECT_EQ(goal->offset, L::kGoal.offset);
  auto missing = FindMotionSlice("root");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(missing.status().message(), HasSubstr("\"root\""));
}

TEST(FeatureLayoutTest, FeatureNamesAreReadableAndUnique) {
  EXPECT_EQ(MotionFeatureName(0), "pose[pelvis].position.x");
  EXPECT_EQ(MotionFeatureName(L::kPose.At(21, L::kPoseVelocity + 1)),
            "pose[right_wrist].velocity.y");
  EXPECT_EQ(MotionFeatureName(L::kFuturePose.At(17, 2)), "future_pose[head].position.z");
  EXPECT_EQ(MotionFeatureName(L::kTrajectory.At(6, L::kTrajectoryPosition + 1)),
            "trajectory[6].position.z");
  EXPECT_EQ(MotionFeatureName(L::kTrajectory.At(3, L::kTrajectoryActions + 4)),
            "trajectory[3].actions.lie_down");
  EXPECT_EQ(MotionFeatureName(L::kContactBlock.At(3)), "contacts[right_ankle]");
  EXPECT_EQ(MotionFeatureName(L::kGoalTrajectory.At(12, L::kGoalTrajectoryDirection)),
            "goal_trajectory[12].direction.x");
  EXPECT_EQ(MotionFeatureName(L::kGoal.At(0, L::kGoalForward + 1)), "goal[0].forward.y");
  EXPECT_EQ(MotionFeatureName(647), "x[647]?");
  EXPECT_EQ(InteractionFeatureName(L::kInteraction.At(L::GridCell(1, 2, 3), L::kCellOccupancy)),
            "interaction[1,2,3].occupancy");
  EXPECT_EQ(InteractionFeatureName(1), "interaction[0,0,0].centre.y");

  std::set<std::string> names;
  for (int i = 0; i < L::kMotionSize; ++i) names.insert(MotionFeatureName(i));
  EXPECT_EQ(names.size(), static_cast<size_t>(L::kMotionSize));
  std::set<std::string> cells;
  for (int i = 0; i < L::kInteractionSize; ++i) cells.insert(InteractionFeatureName(i));
  EXPECT_EQ(cells.size(), static_cast<size_t>(L::kInteractionSize));
}

// The grid layout here is the one scene::InteractionGrid::Query writes.
TEST(FeatureLayoutTest, InteractionLayoutMatchesTheSceneGrid) {
  static_assert(scene::InteractionGrid::kSize == L::kInteractionSize);
  static_assert(scene::InteractionGrid::kCellsPerAxis == L::kGridCellsPerAxis);
  std::array<float, scene::InteractionGrid::kCells> occupancy;
  for (int c = 0; c < L::kGridCells; ++c) occupancy[c] = static_cast<float>(c) / 511.0f;
  const scene::InteractionGrid grid(geometry::Rigid::Identity(), geometry::Vec3(4, 4, 4),
                                    occupancy);
  std::array<float, L::kInteractionSize> out;
  grid.Query(geometry::Rigid::Identity(), absl::MakeSpan(out));
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      for (int k = 0; k < 8; ++k) {
        const int c = L::GridCell(i, j, k);
        const float* cell = &out[L::kInteraction.At(c)];
        // Cells of 1 m over [-4, 4]: centre of cell n is n - 3.5.
        EXPECT_FLOAT_EQ(cell[L::kCellCentre + 0], i - 3.5f);
        EXPECT_FLOAT_EQ(cell[L::kCellCentre + 1], j - 3.5f);
        EXPECT_FLOAT_EQ(cell[L::kCellCentre + 2], k - 3.5f);
        EXPECT_FLOAT_EQ(cell[L::kCellOccupancy], occupancy[c]);
      }
    }
  }
}

}  // namespace
}  // namespace samp::model
