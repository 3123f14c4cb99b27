#include "training/motion_trainer.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/base/seeded_random.h"
#include "core/clip/clip.h"
#include "core/model/dataset.h"
#include "core/model/feature_layout.h"
#include "core/model/motion_net.h"
#include "core/model/motion_state.h"
#include "core/skeleton/skeleton.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/model/test_clips.h"
#include "tests/support/command_run.h"
#include "tests/training/training_test_support.h"
#include "training/rollout_feedback.h"

namespace samp::training {
namespace {

using geometry::Rigid;
using geometry::Vec3;
using model::FeatureLayout;
using ::testing::HasSubstr;

constexpr int kState = FeatureLayout::kMotionSize;
constexpr int kInteraction = FeatureLayout::kInteractionSize;

std::string TempPath(const std::string& name) {
  return testing::TempPath("motion_trainer_test", name);
}

// A box fixed in the world (near TurningWalk's path) as the grid the
// character senses: cell centres relative to the frame's root, occupancy
// a fixed pattern.
std::array<float, kInteraction> WorldGrid(const Rigid& root) {
  std::array<float, kInteraction> grid;
  const Rigid to_root = root.inverse(Eigen::Isometry);
  for (int cell = 0; cell < FeatureLayout::kGridCells; ++cell) {
    const int i = cell / 64, j = cell / 8 % 8, k = cell % 8;
    const Vec3 world(3.5f + 0.1f * i, 0.05f + 0.1f * j, 1.0f + 0.1f * k);
    const Vec3 local = to_root * world;
    float* out = &grid[FeatureLayout::kInteraction.At(cell)];
    out[0] = local.x();
    out[1] = local.y();
    out[2] = local.z();
    out[FeatureLayout::kCellOccupancy] = j < 4 ? 1.0f : 0.25f * static_cast<float>(k % 3);
  }
  return grid;
}

struct ClipFrames {
  clip::Clip clip;
  std::vector<std::array<float, kState>> x, y;
  std::vector<std::array<float, kInteraction>> i;
};

ClipFrames Encode(int frames) {
  ClipFrames out;
  const skeleton::Skeleton body = *skeleton::Skeleton::Create();
  out.clip = model::testing::TurningWalk(body, frames);
  for (int t = 0; t + 1 < frames; ++t) {
    out.x.emplace_back();
    out.y.emplace_back();
    EXPECT_TRUE(model::EncodeTrainingPair(out.clip, t, absl::MakeSpan(out.x.back()),
                                          absl::MakeSpan(out.y.back()))
                    .ok());
    out.i.push_back(WorldGrid(out.clip.frames[t].root));
  }
  return out;
}

// TurningWalk clips of several lengths: training sequences and one test
// sequence.
std::string WriteWalkDataset(const std::string& name) {
  const std::string path = TempPath(name);
  auto writer = model::MotionDatasetWriter::Create(path);
  EXPECT_TRUE(writer.ok()) << writer.status();
  const std::vector<int> lengths = {50, 71, 90, 64};
  for (size_t s = 0; s < lengths.size(); ++s) {
    const bool test = s + 1 == lengths.size();
    EXPECT_TRUE((*writer)
                    ->BeginSequence("walk" + std::to_string(s), test ? "box-test" : "box",
                                    test ? model::Split::kTest : model::Split::kTrain)
                    .ok());
    const ClipFrames frames = Encode(lengths[s]);
    for (size_t t = 0; t < frames.x.size(); ++t) {
      const absl::Status status = (*writer)->AddFrame(frames.x[t], frames.y[t], frames.i[t]);
      EXPECT_TRUE(status.ok()) << status;
    }
  }
  EXPECT_TRUE((*writer)->Finish().ok());
  return path;
}

MotionTrainerConfig SmallConfig() {
  MotionTrainerConfig config;
  model::MotionNetArchitecture& a = config.architecture;
  a.latent_size = 4;
  a.experts = 3;
  a.interaction_encoder = {16, 8};
  a.gating_hidden = {16};
  a.expert_hidden = {32, 24};
  config.encoder_state_hidden = {32, 16};
  config.encoder_interaction_hidden = {16};
  config.epochs = 3;
  config.batch_size = 2;
  config.rollout_length = 20;
  config.learning_rate = 1e-3;
  config.sampling_start_epoch = 1;
  config.sampling_full_epoch = 2;
  return config;
}

std::unique_ptr<const model::MotionDatasetReader> Open(const std::string& path) {
  auto reader = model::MotionDatasetReader::Open(path);
  EXPECT_TRUE(reader.ok()) << reader.status();
  return reader.ok() ? *std::move(reader) : nullptr;
}

void ExpectNear(absl::Span<const float> a, absl::Span<const float> b, float tolerance) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_NEAR(a[k], b[k], tolerance) << "feature " << k;
  }
}

// ---- The feedback of scheduled sampling.

TEST(RolloutTrackerTest, FeedingBackTheTruthRebuildsEachNextFrameOfTheClip) {
  const ClipFrames frames = Encode(80);
  RolloutTracker tracker;
  std::array<float, kState> x = frames.x[0], x_next;
  std::array<float, kInteraction> i_next;
  for (size_t t = 0; t + 1 < frames.x.size(); ++t) {
    tracker.FeedBack(frames.y[t], frames.y[t], frames.i[t + 1], /*truth_holds=*/false,
                     absl::MakeSpan(x_next), absl::MakeSpan(i_next));
    SCOPED_TRACE(::testing::Message() << "step " << t);
    EXPECT_FALSE(tracker.on_truth());
    // Rounding accumulates in the offset over the steps, hence 1e-4.
    ExpectNear(x_next, frames.x[t + 1], 1e-4f);
    ExpectNear(i_next, frames.i[t + 1], 1e-4f);
    x = x_next;
  }
  EXPECT_TRUE(tracker.offset().isApprox(Rigid::Identity(), 1e-4f));
}

// A rollout whose roots drift from the clip's: the fed-back goal and grid
// must stay where the clip's are in the world.
TEST(RolloutTrackerTest, AFedBackRolloutKeepsTheGoalAndTheGridFixedInTheWorld) {
  const ClipFrames frames = Encode(60);
  RolloutTracker tracker;
  std::array<float, kState> x_next;
  std::array<float, kInteraction> i_next;
  for (size_t t = 0; t + 1 < frames.x.size(); ++t) {
    // Each predicted step goes 2 cm further left and turns 1 degree more
    // than the clip's.
    std::array<float, kState> predicted = frames.y[t];
    float* s6 = &predicted[FeatureLayout::kTrajectory.At(FeatureLayout::kCurrentSample)];
    s6[FeatureLayout::kTrajectoryPosition] += 0.02f;
    const float a = 0.0174533f;
    const float dx = s6[FeatureLayout::kTrajectoryDirection],
                dz = s6[FeatureLayout::kTrajectoryDirection + 1];
    s6[FeatureLayout::kTrajectoryDirection] = std::cos(a) * dx + std::sin(a) * dz;
    s6[FeatureLayout::kTrajectoryDirection + 1] = -std::sin(a) * dx + std::cos(a) * dz;
    tracker.FeedBack(predicted, frames.y[t], frames.i[t + 1], /*truth_holds=*/false,
                     absl::MakeSpan(x_next), absl::MakeSpan(i_next));
    // The rollout's world root: the clip's, moved by the offset.
    const Rigid truth_root = frames.clip.frames[t + 1].root;
    const Rigid rollout_root = truth_root * tracker.offset();
    const model::MotionState fed = model::DecodeState(x_next, rollout_root);
    const model::MotionState truth = model::DecodeState(frames.x[t + 1], truth_root);
    SCOPED_TRACE(::testing::Message() << "step " << t);
    for (int k = 0; k < FeatureLayout::kWindowSamples; ++k) {
      EXPECT_TRUE(fed.goals[k].position.isApprox(truth.goals[k].position, 1e-4f));
      EXPECT_TRUE(fed.goals[k].forward.isApprox(truth.goals[k].forward, 1e-4f));
    }
    EXPECT_TRUE(i_next == WorldGrid(rollout_root) ||
                std::equal(i_next.begin(), i_next.end(), WorldGrid(rollout_root).begin(),
                           [](float p, float q) { return std::abs(p - q) < 1e-4f; }));
  }
  // 59 steps of 2 cm and 1 degree: the rollout has really left the clip.
  EXPECT_GT(tracker.offset().translation().norm(), 0.4f);
}

// ---- The trainer.

TEST(MotionTrainerTest, TheExportedDecoderEqualsLibtorchsAndSurvivesAFileRoundTrip) {
  const std::string path = WriteWalkDataset("walk.sampds");
  const auto dataset = Open(path);
  MotionTrainerConfig config = SmallConfig();
  config.epochs = 1;
  auto trainer = MotionTrainer::Create(config, *dataset);
  ASSERT_TRUE(trainer.ok()) << trainer.status();
  // Trained weights, so the biases are not their zero initialisation.
  ASSERT_TRUE((*trainer)->TrainEpoch(nullptr).ok());
  auto net = (*trainer)->Export();
  ASSERT_TRUE(net.ok()) << net.status();

  auto arrays = dataset->Load(std::nullopt);
  ASSERT_TRUE(arrays.ok());
  const int count = 9;
  nn::Matrix x(kState, count), i(kInteraction, count), z(config.architecture.latent_size, count);
  base::SeededRandom random(7);
  for (int c = 0; c < count; ++c) {
    const size_t f = 17 * c;
    std::copy_n(&arrays->x[f * kState], kState, x.col(c).data());
    arrays->Interaction(f, absl::MakeSpan(i.col(c).data(), kInteraction));
    for (int l = 0; l < z.rows(); ++l) z(l, c) = random.Normal();
  }
  auto torch_y = (*trainer)->TorchEvaluate(x, i, z);
  ASSERT_TRUE(torch_y.ok()) << torch_y.status();
  model::MotionNetScratch scratch;
  nn::Matrix engine_y;
  ASSERT_TRUE((*net)->Evaluate(x, i, z, &scratch, &engine_y).ok());
  const float scale = std::max(1.0f, torch_y->cwiseAbs().maxCoeff());
  EXPECT_LE((engine_y - *torch_y).cwiseAbs().maxCoeff(), 1e-4f * scale);

  const std::string weights = TempPath("motionnet.safetensors");
  ASSERT_TRUE((*net)->Save(weights).ok());
  auto loaded = model::MotionNet::Load(weights);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  nn::Matrix loaded_y;
  ASSERT_TRUE((*loaded)->Evaluate(x, i, z, &scratch, &loaded_y).ok());
  EXPECT_EQ(loaded_y, engine_y);
}

TEST(MotionTrainerTest, ResumingFromACheckpointEqualsTheUninterruptedRun) {
  const std::string path = WriteWalkDataset("walk.sampds");
  const auto dataset = Open(path);
  const MotionTrainerConfig config = SmallConfig();  // epoch 2 feeds predictions back
  auto straight = MotionTrainer::Create(config, *dataset);
  ASSERT_TRUE(straight.ok());
  ASSERT_TRUE((*straight)->TrainEpoch(nullptr).ok());
  ASSERT_TRUE((*straight)->TrainEpoch(nullptr).ok());

  auto first = MotionTrainer::Create(config, *dataset);
  ASSERT_TRUE((*first)->TrainEpoch(nullptr).ok());
  const std::string checkpoint = TempPath("checkpoint.pt");
  ASSERT_TRUE((*first)->SaveCheckpoint(checkpoint).ok());
  auto resumed = MotionTrainer::Create(config, *dataset);
  ASSERT_TRUE((*resumed)->LoadCheckpoint(checkpoint).ok());
  EXPECT_EQ((*resumed)->epochs_done(), 1);
  ASSERT_TRUE((*resumed)->TrainEpoch(nullptr).ok());
  EXPECT_EQ((*resumed)->Parameters(), (*straight)->Parameters());
  ASSERT_EQ((*resumed)->history().size(), 2u);
  EXPECT_EQ((*resumed)->history()[1].train_recon, (*straight)->history()[1].train_recon);

  MotionTrainerConfig other = config;
  other.seed = 2;
  auto stranger = MotionTrainer::Create(other, *dataset);
  const absl::Status refused = (*stranger)->LoadCheckpoint(checkpoint);
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(refused.message(), HasSubstr("another config"));
}

TEST(MotionTrainerTest, TheScheduleRampsSamplingAndDecaysTheLearningRate) {
  MotionTrainerConfig config;  // 100 epochs, C1 30, C2 60, 5e-5 to 2 %
  EXPECT_EQ(config.SamplingProbability(1), 0);
  EXPECT_EQ(config.SamplingProbability(30), 0);
  EXPECT_DOUBLE_EQ(config.SamplingProbability(45), 0.5);
  EXPECT_EQ(config.SamplingProbability(60), 1);
  EXPECT_EQ(config.SamplingProbability(100), 1);
  EXPECT_DOUBLE_EQ(config.LearningRate(1), 5e-5);
  EXPECT_DOUBLE_EQ(config.LearningRate(100), 5e-5 * 0.02);
  EXPECT_DOUBLE_EQ(config.LearningRate(50), 5e-5 * (1 - 0.98 * 49.0 / 99.0));
}

TEST(MotionTrainerTest, ConfigErrorsNameTheField) {
  auto error = [](void (*change)(MotionTrainerConfig*)) {
    MotionTrainerConfig config;
    change(&config);
    return std::string(config.Validate().message());
  };
  EXPECT_THAT(error([](MotionTrainerConfig* c) { c->epochs = 0; }),
              HasSubstr("MotionTrainerConfig.epochs"));
  EXPECT_THAT(error([](MotionTrainerConfig* c) { c->rollout_length = 0; }),
              HasSubstr("MotionTrainerConfig.rollout_length"));
  EXPECT_THAT(error([](MotionTrainerConfig* c) { c->sampling_full_epoch = 10; }),
              HasSubstr("MotionTrainerConfig.sampling_full_epoch"));
  EXPECT_THAT(error([](MotionTrainerConfig* c) { c->learning_rate = 0; }),
              HasSubstr("MotionTrainerConfig.learning_rate"));
  EXPECT_THAT(error([](MotionTrainerConfig* c) { c->encoder_state_hidden = {}; }),
              HasSubstr("MotionTrainerConfig.encoder_state_hidden"));
  EXPECT_THAT(error([](MotionTrainerConfig* c) { c->architecture.state_size = 600; }),
              HasSubstr("MotionTrainerConfig.architecture.state_size"));
  EXPECT_THAT(error([](MotionTrainerConfig* c) { c->threads = 0; }),
              HasSubstr("MotionTrainerConfig.threads"));
  EXPECT_TRUE(MotionTrainerConfig().Validate().ok());
}

// The CI run: a tiny training on the studio's mini dataset, through
// the command, with scheduled sampling switched on after the first epoch.
TEST(MotionTrainerCommandTest, ATinyRunOnTheMiniDatasetLowersTheLosses) {
  const std::string data = TempPath("mini");
  const ::samp::testing::CommandRun generated =
      ::samp::testing::RunCommand(SAMP_STUDIO_BINARY, "generate --mini --out=" + data);
  // 3: written, but the mini set misses a quality target (docs/quality.md).
  ASSERT_TRUE(generated.exit_status == 0 || generated.exit_status == 3) << generated.output;
  const std::string out = TempPath("run");
  const ::samp::testing::CommandRun run =
      testing::RunTrain("motionnet --data=" + data + "/motionnet.sampds --out=" + out +
                        " --config=" SAMP_SOURCE_DIR "/training/configs/motionnet-tiny.json");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("motionnet epoch 4/4"));
  std::ifstream csv(out + "/losses.csv");
  std::string line;
  std::vector<std::vector<double>> rows;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "epoch,train_recon,train_kl,test_recon,test_joint_cm,sampling_probability,"
            "learning_rate,seconds");
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_LT(rows[3][1], rows[0][1]);  // train recon
  EXPECT_LT(rows[3][3], rows[0][3]);  // test recon
  EXPECT_GT(rows[3][5], 0);           // predictions were fed back
  auto net = model::MotionNet::Load(out + "/motionnet.safetensors");
  EXPECT_TRUE(net.ok()) << net.status();
}

}  // namespace
}  // namespace samp::training
