// The studio's locomotion measured the way real motion capture is
// (studio/realism): over 20 styles on the walk and run scenarios, every
// bounded figure lies in its bound (docs/quality.md, "Realism: the studio
// after the new locomotion"), and no joint moves faster than real feet do.
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "studio/locomotion.h"
#include "studio/realism/keypoints.h"
#include "studio/realism/realism.h"
#include "studio/scenarios.h"
#include "studio/style.h"

namespace samp::studio::realism {
namespace {

constexpr int kStyles = 20;

std::vector<FileMeasure> Record(Scenario scenario) {
  absl::StatusOr<LocomotionScript> script = BuildScenario(scenario, /*route_seed=*/1);
  EXPECT_TRUE(script.ok()) << script.status();
  std::vector<FileMeasure> out;
  for (int seed = 1; seed <= kStyles; ++seed) {
    absl::StatusOr<clip::Clip> clip = Locomote(*script, DrawStyle(seed));
    EXPECT_TRUE(clip.ok()) << clip.status();
    if (!clip.ok()) continue;
    out.push_back(MeasureFile(KeypointsFromClip(*clip), absl::StrCat("style ", seed)));
  }
  return out;
}

struct Bound {
  Stat stat;
  double lo, hi;
};

// Every style's figure (NaN: the style has no such stride) lies in its
// bound, and all but one style have it.
void ExpectEveryStyleWithin(const std::vector<FileMeasure>& files,
                            const std::vector<Bound>& bounds) {
  for (const Bound& b : bounds) {
    int measured = 0;
    for (const FileMeasure& f : files) {
      const double v = f.values[static_cast<int>(b.stat)];
      if (std::isnan(v)) continue;
      ++measured;
      EXPECT_GE(v, b.lo) << Info(b.stat).key << ", " << f.path;
      EXPECT_LE(v, b.hi) << Info(b.stat).key << ", " << f.path;
    }
    EXPECT_GE(measured, kStyles - 1) << Info(b.stat).key;
  }
}

TEST(GaitRealismTest, WalkingIsInsideTheRealRanges) {
  const std::vector<FileMeasure> walks = Record(Scenario::kWalk);
  ASSERT_EQ(walks.size(), static_cast<size_t>(kStyles));
  ExpectEveryStyleWithin(walks, {{Stat::kKneeHeelStrike, 15, 30},
                                 {Stat::kKneeLoading, 27, 50},
                                 {Stat::kKneeMidStance, 0, 10},
                                 {Stat::kKneeSwing, 60, 80},
                                 {Stat::kHipExtension, 15, 40},
                                 {Stat::kPitchHeelStrike, 15, 40},
                                 {Stat::kPitchToeOff, -77, -51},
                                 {Stat::kToeClearance, 0.02, 0.07},
                                 {Stat::kBob, 0.02, 0.08},
                                 {Stat::kSway, 0.04, 0.12},
                                 {Stat::kHeadLateral, 0.04, 0.2},
                                 {Stat::kWristSwing, 0.2, 0.6},
                                 {Stat::kMaxJointSpeed, 0, 8}});
}

// Each style's step length is where real walkers' is at its speed: on
// the relation fitted to the CMU walking strides (step / L = 1.132
// Fr^0.398), within the real strides' scatter about it (log residuals
// -0.138 to +0.178; docs/quality.md, "Realism: walking on the real speed
// relation").
TEST(GaitRealismTest, WalkingStepsFollowTheRealSpeedRelation) {
  const std::vector<FileMeasure> walks = Record(Scenario::kWalk);
  ASSERT_EQ(walks.size(), static_cast<size_t>(kStyles));
  for (const FileMeasure& f : walks) {
    const double froude = f.values[static_cast<int>(Stat::kFroude)];
    const double step = f.values[static_cast<int>(Stat::kStepLength)];
    ASSERT_FALSE(std::isnan(froude) || std::isnan(step)) << f.path;
    const double residual = std::log(step / (1.132 * std::pow(froude, 0.398)));
    EXPECT_GT(residual, -0.138) << f.path << ": step " << step << " L at Froude " << froude;
    EXPECT_LT(residual, 0.178) << f.path << ": step " << step << " L at Froude " << froude;
  }
}

TEST(GaitRealismTest, RunningHasFlightAndNoCrouch) {
  const std::vector<FileMeasure> runs = Record(Scenario::kRun);
  ASSERT_EQ(runs.size(), static_cast<size_t>(kStyles));
  ExpectEveryStyleWithin(runs, {{Stat::kRunKneeMidStance, 0, 30},
                                {Stat::kRunFlightShare, 0.35, 1},
                                // Runners' pelvis rises and falls 3-15 cm,
                                // 5-10 running efficiently (CMU 09_01:
                                // 0.099 L).
                                {Stat::kRunBob, 0.05, 0.15},
                                {Stat::kMaxJointSpeed, 0, 8}});
}

}  // namespace
}  // namespace samp::studio::realism
