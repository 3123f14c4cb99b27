// Runs the samp-studio binary (its path is SAMP_STUDIO_BINARY) on clip files
// written to a temporary folder and checks its report and exit status.
#include <unistd.h>

#include <cstdio>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/studio/run_studio.h"
#include "tests/studio/synthetic_clips.h"

namespace samp::studio {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using testing::CommandRun;
using testing::RunStudio;

class StudioCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const skeleton::Skeleton sk = *skeleton::Skeleton::Create();
    dir_ = ::testing::TempDir();
    ASSERT_TRUE(clip::WriteClipFile(testing::CleanWalk(sk, 60), Path("walk_a.clip")).ok());
    ASSERT_TRUE(clip::WriteClipFile(testing::CleanWalk(sk, 50, 20.0f), Path("walk_b.clip")).ok());
    ASSERT_TRUE(
        clip::WriteClipFile(testing::GlidingRestPose(sk, 1.0f, 40), Path("sliding.clip")).ok());
  }
  std::string Path(const std::string& name) const {
    return dir_ + "/studio_command_" + std::to_string(getpid()) + "_" + name;
  }

  std::string dir_;
};

TEST_F(StudioCommandTest, CleanClipsPassAndReportEveryFigure) {
  const CommandRun run =
      RunStudio("check --group walk " + Path("walk_a.clip") + " " + Path("walk_b.clip"));
  EXPECT_EQ(run.exit_status, 0) << run.output;
  for (const char* figure : {"foot skating", "bone length error", "feet below floor",
                             "joint limits", "pelvis jerk", "overall (2 clips, 110 frames)"}) {
    EXPECT_THAT(run.output, HasSubstr(figure));
  }
  EXPECT_THAT(run.output, HasSubstr("diversity APD walk (2 clips, 50 common frames"));
  EXPECT_THAT(run.output, HasSubstr("paper: captured 5.95, SAMP 5.63"));
  EXPECT_THAT(run.output, Not(HasSubstr("FAIL")));
  EXPECT_THAT(run.output, HasSubstr("result: PASS"));
}

TEST_F(StudioCommandTest, SlidingFeetFail) {
  const CommandRun run = RunStudio("check " + Path("walk_a.clip") + " " + Path("sliding.clip"));
  EXPECT_EQ(run.exit_status, 3) << run.output;
  EXPECT_THAT(run.output, HasSubstr("100.000 % of 39 frames"));
  EXPECT_THAT(run.output, HasSubstr("diversity APD all ungrouped clips (2 clips, 40 common"));
  EXPECT_THAT(run.output, HasSubstr("result: FAIL"));
}

TEST_F(StudioCommandTest, UnreadableFileIsExitOne) {
  const CommandRun run = RunStudio("check " + Path("walk_a.clip") + " " + Path("missing.clip"));
  EXPECT_EQ(run.exit_status, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("missing.clip"));
}

TEST_F(StudioCommandTest, UsageErrorsAreExitTwo) {
  EXPECT_EQ(RunStudio("").exit_status, 2);
  EXPECT_EQ(RunStudio("check").exit_status, 2);
  EXPECT_EQ(RunStudio("frobnicate " + Path("walk_a.clip")).exit_status, 2);
  EXPECT_EQ(RunStudio("check --bogus " + Path("walk_a.clip")).exit_status, 2);
  EXPECT_EQ(RunStudio("check " + Path("walk_a.clip") + " --group").exit_status, 2);
  EXPECT_EQ(RunStudio("check --floor=abc " + Path("walk_a.clip")).exit_status, 2);
}

}  // namespace
}  // namespace samp::studio
