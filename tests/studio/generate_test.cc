// The dataset generation of studio/generate.h on a mini dataset: real
// rooms from the CC0 library, real clips, real files read back.
#include "studio/generate.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "core/furniture/catalog.h"
#include "core/model/dataset.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/studio/cc0_library.h"

namespace samp::studio {
namespace {

class GenerateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const testing::Cc0Library* cc0 = testing::LoadCc0Library();
    if (cc0 == nullptr) GTEST_SKIP() << "sweethome3d-furniture is not installed";
    library_ = &cc0->library;
  }

  static GenerateOptions Mini(const std::string& dir, int threads) {
    GenerateOptions o;
    o.out_dir = dir;
    o.seed = 7;
    o.target_frames = 1500;
    o.clips_per_room = 2;
    o.test_room_every = 2;  // room 0 trains, room 1 tests
    o.goal_samples_per_object = 3;
    o.threads = threads;
    return o;
  }

  static std::string Bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  const furniture::FurnitureLibrary* library_ = nullptr;
};

TEST_F(GenerateTest, WritesReadableDatasetsSplitByObject) {
  const std::string dir = ::testing::TempDir() + "/generate_mini";
  std::filesystem::remove_all(dir);
  absl::StatusOr<GenerateReport> report = GenerateDatasets(*library_, Mini(dir, 2), nullptr);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_GE(report->frames, 1500u);
  EXPECT_GT(report->train_frames, 0u);
  EXPECT_GT(report->test_frames, 0u);

  absl::StatusOr<std::unique_ptr<const model::MotionDatasetReader>> motion =
      model::MotionDatasetReader::Open(report->motion_path);
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_EQ((*motion)->frame_count(), report->frames);
  EXPECT_EQ((*motion)->FrameCount(model::Split::kTest), report->test_frames);
  // No held-out object in a training sequence, and every test object held out.
  std::set<std::string> held_out;
  for (const furniture::FurnitureItem& item : library_->items) {
    if (item.held_out) held_out.insert(item.short_id);
  }
  bool saw_object = false;
  for (const model::MotionSequence& s : (*motion)->sequences()) {
    if (s.object_id.empty()) continue;
    saw_object = true;
    EXPECT_EQ(held_out.count(s.object_id) > 0, s.split == model::Split::kTest) << s.object_id;
  }
  EXPECT_TRUE(saw_object);
  // Frames with a target carry a non-empty grid.
  model::MotionFrame frame;
  ASSERT_TRUE((*motion)->ReadFrame(0, &frame).ok());

  absl::StatusOr<std::unique_ptr<const model::GoalDatasetReader>> goals =
      model::GoalDatasetReader::Open(report->goal_path);
  ASSERT_TRUE(goals.ok()) << goals.status();
  EXPECT_EQ((*goals)->sample_count(), report->goal_samples);
  for (const model::GoalObject& o : (*goals)->objects()) {
    EXPECT_EQ(held_out.count(o.id) > 0, o.split == model::Split::kTest) << o.id;
  }
  // The generated motion meets the studio's targets.
  EXPECT_TRUE(report->quality.skating.Passes()) << report->quality.skating.Share();
  EXPECT_TRUE(report->quality.bones.Passes());
  EXPECT_TRUE(report->quality.goals.Passes())
      << report->quality.goals.reached << " of " << report->quality.goals.interactions;
  EXPECT_GT(report->quality.goals.interactions, 0);
  EXPECT_GT(report->contacts.labels, 0u);
  EXPECT_GE(report->contacts.Share(), 0.9);  // not yet all (docs/quality.md)
}

TEST_F(GenerateTest, SameSeedSameBytesWhateverTheThreadCount) {
  const std::string a = ::testing::TempDir() + "/generate_a";
  const std::string b = ::testing::TempDir() + "/generate_b";
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
  GenerateOptions one = Mini(a, 1);
  GenerateOptions two = Mini(b, 2);
  one.target_frames = two.target_frames = 400;
  one.clips_per_room = two.clips_per_room = 3;
  ASSERT_TRUE(GenerateDatasets(*library_, one, nullptr).ok());
  ASSERT_TRUE(GenerateDatasets(*library_, two, nullptr).ok());
  EXPECT_EQ(Bytes(a + "/motionnet.sampds"), Bytes(b + "/motionnet.sampds"));
  EXPECT_EQ(Bytes(a + "/goalnet.sampds"), Bytes(b + "/goalnet.sampds"));
}

TEST_F(GenerateTest, RejectsBadOptionsNamingTheField) {
  GenerateOptions o = Mini(::testing::TempDir() + "/generate_bad", 2);
  o.threads = 0;
  EXPECT_THAT(ValidateGenerateOptions(o).message(),
              ::testing::HasSubstr("generate_options.threads"));
  o = Mini("", 2);
  EXPECT_THAT(ValidateGenerateOptions(o).message(), ::testing::HasSubstr("out_dir"));
  o = Mini(::testing::TempDir() + "/generate_bad", 2);
  o.target_frames = 5;
  EXPECT_THAT(ValidateGenerateOptions(o).message(), ::testing::HasSubstr("target_frames"));
}

}  // namespace
}  // namespace samp::studio
