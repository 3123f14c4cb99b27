// The training data's pelvis heights: the in-process studio set is
// deterministic, fills every speed bin and is highest standing; clip
// folders count only the frames that neither sit nor lie.
#include "tools/motion_eval/pelvis_reference.h"

#include <filesystem>
#include <fstream>
#include <string>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"
#include "gtest/gtest.h"
#include "tools/motion_eval/metrics.h"

namespace samp::motion_eval {
namespace {

using skeleton::Joint;

TEST(StudioPelvisReferenceTest, FillsEveryBinAndRepeats) {
  StudioReferenceOptions options;
  options.walk_clips = 4;
  options.run_clips = 3;
  options.turn_clips = 2;
  absl::StatusOr<PelvisReference> a = StudioPelvisReference(options);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->clips, 9u);
  EXPECT_EQ(a->source, "studio locomotion, 9 clips");
  for (int b = 0; b < kSpeedBinCount; ++b) {
    EXPECT_GE(a->heights.frames[b], MetricOptions{}.pelvis_min_frames) << SpeedBinName(b);
    // No body walks or runs above its rest height, or crouched.
    EXPECT_GT(a->heights.MeanShare(b), 0.7) << SpeedBinName(b);
    EXPECT_LE(a->heights.MeanShare(b), 1.0) << SpeedBinName(b);
  }
  // Walkers are lower than standing: they dip in double support. Runners
  // (from 2 m/s) dip in mid-stance but are thrown above standing height in
  // flight, so on average they are about as high. Both vault over a
  // nearly straight stance leg: neither is more than a few percent lower.
  for (int b = 1; b < kSpeedBinCount; ++b) {
    if (b < kSpeedBinCount - 1 && kSpeedBinEdges[b] <= 2.0f) {
      EXPECT_LT(a->heights.MeanShare(b), a->heights.MeanShare(0)) << SpeedBinName(b);
    }
    EXPECT_GT(a->heights.MeanShare(b), 0.9) << SpeedBinName(b);
  }
  absl::StatusOr<PelvisReference> again = StudioPelvisReference(options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->heights.frames, a->heights.frames);
  EXPECT_EQ(again->heights.share_sum, a->heights.share_sum);
  // Another seed, other performers.
  options.first_seed = 50;
  absl::StatusOr<PelvisReference> other = StudioPelvisReference(options);
  ASSERT_TRUE(other.ok());
  EXPECT_NE(other->heights.share_sum, a->heights.share_sum);
  options.run_clips = -1;
  EXPECT_TRUE(absl::IsInvalidArgument(StudioPelvisReference(options).status()));
  options.walk_clips = options.run_clips = options.turn_clips = 0;
  EXPECT_TRUE(absl::IsInvalidArgument(StudioPelvisReference(options).status()));
}

// A still clip of the default body in the rest pose whose frames from
// `sit_from` on carry a sit weight.
clip::Clip StillClip(int frames, int sit_from, float pelvis_height) {
  const skeleton::Skeleton body = *skeleton::Skeleton::Create();
  clip::Clip clip;
  clip.sequence_id = "still";
  for (int f = 0; f < frames; ++f) {
    clip::Frame frame;
    frame.joints = skeleton::ForwardKinematics(body, skeleton::Pose::Rest(body));
    frame.joints.positions[skeleton::Index(Joint::kPelvis)].y() = pelvis_height;
    frame.root = skeleton::RootFrame(frame.joints, 0.0f);
    if (f >= sit_from) frame.actions = {0.6f, 0.0f, 0.0f, 0.4f, 0.0f};
    clip.frames.push_back(frame);
  }
  return clip;
}

TEST(ClipsPelvisReferenceTest, CountsFramesThatNeitherSitNorLie) {
  const std::string folder = ::testing::TempDir() + "/pelvis_reference_clips";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  EXPECT_TRUE(absl::IsNotFound(ClipsPelvisReference(folder).status()));  // no clip yet
  const float rest = DefaultRestPelvisHeight();
  ASSERT_TRUE(clip::WriteClipFile(StillClip(10, 6, 0.9f * rest), folder + "/a.sampclip").ok());
  ASSERT_TRUE(clip::WriteClipFile(StillClip(4, 4, 0.8f * rest), folder + "/b.sampclip").ok());
  std::ofstream(folder + "/notes.txt") << "not a clip";
  absl::StatusOr<PelvisReference> r = ClipsPelvisReference(folder);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->clips, 2u);
  EXPECT_EQ(r->heights.frames[0], 10u);  // 6 of a, 4 of b
  EXPECT_NEAR(r->heights.MeanShare(0), (6 * 0.9 + 4 * 0.8) / 10, 1e-5);
  EXPECT_TRUE(absl::IsNotFound(ClipsPelvisReference(folder + "/missing").status()));
}

}  // namespace
}  // namespace samp::motion_eval
