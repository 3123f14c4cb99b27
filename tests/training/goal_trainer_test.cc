#include "training/goal_trainer.h"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/base/seeded_random.h"
#include "core/model/dataset.h"
#include "core/model/feature_layout.h"
#include "core/model/goal_net.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/command_run.h"
#include "tests/training/training_test_support.h"

namespace samp::training {
namespace {

using model::FeatureLayout;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return testing::TempPath("goal_trainer_test", name);
}

// A learnable GoalNet dataset: each object is a box whose lower part (up to
// its seat height) is occupied; its goal sits on the seat, slightly in
// front of the centre, facing a per-object direction near +Z. Samples
// rescale the object along x, y, z as the studio's augmentation does. With
// `test_repeats_train`, test object k is a copy of training object k (its
// samples included), so that test errors must fall as training ones do.
std::string WriteDataset(const std::string& name, int train_objects, int test_objects,
                         int samples_per_object, bool test_repeats_train = false) {
  const std::string path = TempPath(name);
  auto writer = model::GoalDatasetWriter::Create(path);
  EXPECT_TRUE(writer.ok()) << writer.status();
  for (int o = 0; o < train_objects + test_objects; ++o) {
    const int source = test_repeats_train && o >= train_objects ? o - train_objects : o;
    base::SeededRandom random(42 + 1000 * static_cast<uint64_t>(source));
    const model::Split split = o < train_objects ? model::Split::kTrain : model::Split::kTest;
    auto object = (*writer)->AddObject("object" + std::to_string(o), split);
    EXPECT_TRUE(object.ok()) << object.status();
    const float hx = random.Uniform(0.25f, 0.6f), hy = random.Uniform(0.3f, 0.5f),
                hz = random.Uniform(0.25f, 0.6f);
    const float seat = random.Uniform(-0.3f, 0.3f) * hy;
    const float yaw = random.Uniform(-0.5f, 0.5f), pitch = random.Uniform(-0.2f, 0.2f);
    for (int k = 0; k < samples_per_object; ++k) {
      const geometry::Vec3 scale(random.Uniform(0.8f, 1.2f), random.Uniform(0.8f, 1.2f),
                                 random.Uniform(0.8f, 1.2f));
      std::vector<float> grid(FeatureLayout::kInteractionSize);
      for (int i = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j) {
          for (int c = 0; c < 8; ++c) {
            const int at = 4 * ((i * 8 + j) * 8 + c);
            const float y = ((j + 0.5f) / 4 - 1) * hy;
            grid[at] = ((i + 0.5f) / 4 - 1) * hx * scale.x();
            grid[at + 1] = y * scale.y();
            grid[at + 2] = ((c + 0.5f) / 4 - 1) * hz * scale.z();
            grid[at + 3] = y <= seat ? 1.0f : 0.0f;
          }
        }
      }
      // Every goal feature varies, so none has its deviation replaced by 1.
      const std::vector<float> goal = {0.2f * hx * static_cast<float>(scale.x()),
                                       seat * static_cast<float>(scale.y()),
                                       0.3f * hz * static_cast<float>(scale.z()),
                                       std::sin(yaw) * std::cos(pitch),
                                       std::sin(pitch),
                                       std::cos(yaw) * std::cos(pitch)};
      EXPECT_TRUE((*writer)->AddSample(*object, scale, grid, goal).ok());
    }
  }
  auto summary = (*writer)->Finish();
  EXPECT_TRUE(summary.ok()) << summary.status();
  return path;
}

std::unique_ptr<const model::GoalDatasetReader> OpenSmall() {
  static const std::string path = WriteDataset("small.sampds", 4, 2, 24);
  auto reader = model::GoalDatasetReader::Open(path);
  EXPECT_TRUE(reader.ok()) << reader.status();
  return std::move(*reader);
}

GoalTrainerConfig SmallConfig(int epochs) {
  GoalTrainerConfig config;
  config.epochs = epochs;
  config.batch_size = 16;
  return config;
}

TEST(GoalTrainerConfigTest, DefaultsAreTheMethods) {
  const GoalTrainerConfig config;
  EXPECT_TRUE(config.Validate().ok());
  EXPECT_EQ(config.architecture.condition_encoder, (std::vector<int>{512, 512, 64}));
  EXPECT_EQ(config.encoder_hidden, (std::vector<int>{32, 16, 8}));
  EXPECT_EQ(config.architecture.latent_size, 3);
  EXPECT_EQ(config.epochs, 100);
  EXPECT_EQ(config.batch_size, 32);
  EXPECT_DOUBLE_EQ(config.learning_rate, 1e-3);
  EXPECT_DOUBLE_EQ(config.kl_weight, 0.1);
}

TEST(GoalTrainerConfigTest, ErrorsNameTheField) {
  struct Case {
    void (*edit)(GoalTrainerConfig*);
    const char* field;
  };
  const Case cases[] = {
      {[](GoalTrainerConfig* c) { c->epochs = 0; }, "GoalTrainerConfig.epochs"},
      {[](GoalTrainerConfig* c) { c->batch_size = 0; }, "GoalTrainerConfig.batch_size"},
      {[](GoalTrainerConfig* c) { c->learning_rate = 0; }, "GoalTrainerConfig.learning_rate"},
      {[](GoalTrainerConfig* c) { c->learning_rate = std::nan(""); },
       "GoalTrainerConfig.learning_rate"},
      {[](GoalTrainerConfig* c) { c->kl_weight = -1; }, "GoalTrainerConfig.kl_weight"},
      {[](GoalTrainerConfig* c) { c->progress_every = 0; }, "GoalTrainerConfig.progress_every"},
      {[](GoalTrainerConfig* c) {
         c->encoder_hidden = {32, 0};
       },
       "GoalTrainerConfig.encoder_hidden[1]"},
      {[](GoalTrainerConfig* c) { c->architecture.latent_size = 0; },
       "GoalTrainerConfig.architecture"},
      {[](GoalTrainerConfig* c) { c->architecture.goal_size = 5; },
       "GoalTrainerConfig.architecture.goal_size"},
      {[](GoalTrainerConfig* c) { c->architecture.interaction_size = 16; },
       "GoalTrainerConfig.architecture.interaction_size"},
  };
  for (const Case& c : cases) {
    GoalTrainerConfig config;
    c.edit(&config);
    const absl::Status status = config.Validate();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_THAT(std::string(status.message()), HasSubstr(c.field));
  }
}

TEST(GoalTrainerTest, TrainingLowersTheLosses) {
  const std::string path = WriteDataset("repeat.sampds", 4, 2, 24, /*test_repeats_train=*/true);
  auto dataset = model::GoalDatasetReader::Open(path);
  ASSERT_TRUE(dataset.ok()) << dataset.status();
  auto trainer = GoalTrainer::Create(SmallConfig(20), **dataset);
  ASSERT_TRUE(trainer.ok()) << trainer.status();
  const GoalTestErrors test_before = (*trainer)->EvaluateTest();
  for (int e = 0; e < 20; ++e) ASSERT_TRUE((*trainer)->TrainEpoch(nullptr).ok());
  const std::vector<GoalEpochLosses>& h = (*trainer)->history();
  ASSERT_EQ(h.size(), 20u);
  EXPECT_LT(h.back().train_recon, 0.5 * h.front().train_recon);
  EXPECT_LT(h.back().test_recon, test_before.recon);
  EXPECT_GT(test_before.position_m, 0);
  EXPECT_GT(test_before.angle_deg, 0);
  EXPECT_LT(h.back().test_position_m, test_before.position_m);
  EXPECT_LT(h.back().test_angle_deg, test_before.angle_deg);
  EXPECT_EQ(h.back().epoch, 20);
  EXPECT_EQ((*trainer)->TrainEpoch(nullptr).status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(GoalTrainerTest, NeedsTrainingSamples) {
  const std::string path = WriteDataset("test_only.sampds", 0, 1, 4);
  auto reader = model::GoalDatasetReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ(GoalTrainer::Create(SmallConfig(1), **reader).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

// The exported file, loaded by the engine, decodes what libtorch decodes.
TEST(GoalTrainerTest, ExportedModelMatchesTorchDecoder) {
  auto dataset = OpenSmall();
  auto trainer = GoalTrainer::Create(SmallConfig(2), *dataset);
  ASSERT_TRUE(trainer.ok()) << trainer.status();
  for (int e = 0; e < 2; ++e) ASSERT_TRUE((*trainer)->TrainEpoch(nullptr).ok());
  auto exported = (*trainer)->Export();
  ASSERT_TRUE(exported.ok()) << exported.status();
  const std::string path = TempPath("parity.safetensors");
  ASSERT_TRUE((*exported)->Save(path).ok());
  auto net = model::GoalNet::Load(path);
  ASSERT_TRUE(net.ok()) << net.status();

  model::GoalSample sample;
  base::SeededRandom random(7);
  model::GoalNetScratch scratch;
  for (uint64_t index : {uint64_t{0}, dataset->sample_count() - 1}) {
    ASSERT_TRUE(dataset->ReadSample(index, &sample).ok());
    const nn::Vector grid = Eigen::Map<const nn::Vector>(sample.grid.data(), sample.grid.size());
    nn::Matrix z(3, 16);
    for (Eigen::Index i = 0; i < z.size(); ++i) z.data()[i] = 2 * random.Normal();
    nn::Matrix engine;
    ASSERT_TRUE((*net)->Decode(grid, z, &scratch, &engine).ok());
    auto torch_goals = (*trainer)->TorchDecode(grid, z);
    ASSERT_TRUE(torch_goals.ok()) << torch_goals.status();
    ASSERT_EQ(engine.rows(), 6);
    ASSERT_EQ(engine.cols(), 16);
    const float scale = torch_goals->cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.0f);
    EXPECT_LE((engine - *torch_goals).cwiseAbs().maxCoeff(), 1e-4f * scale) << "engine\n"
                                                                            << engine << "\ntorch\n"
                                                                            << *torch_goals;
  }
}

TEST(GoalTrainerTest, ResumeReproducesTheUninterruptedRun) {
  auto dataset = OpenSmall();
  auto straight = GoalTrainer::Create(SmallConfig(4), *dataset);
  ASSERT_TRUE(straight.ok()) << straight.status();
  for (int e = 0; e < 4; ++e) ASSERT_TRUE((*straight)->TrainEpoch(nullptr).ok());

  const std::string checkpoint = TempPath("resume.pt");
  {
    auto first = GoalTrainer::Create(SmallConfig(4), *dataset);
    ASSERT_TRUE(first.ok()) << first.status();
    for (int e = 0; e < 2; ++e) ASSERT_TRUE((*first)->TrainEpoch(nullptr).ok());
    ASSERT_TRUE((*first)->SaveCheckpoint(checkpoint).ok());
  }
  auto resumed = GoalTrainer::Create(SmallConfig(4), *dataset);
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  ASSERT_TRUE((*resumed)->LoadCheckpoint(checkpoint).ok());
  EXPECT_EQ((*resumed)->epochs_done(), 2);
  for (int e = 0; e < 2; ++e) ASSERT_TRUE((*resumed)->TrainEpoch(nullptr).ok());

  EXPECT_EQ((*resumed)->Parameters(), (*straight)->Parameters());
  ASSERT_EQ((*resumed)->history().size(), 4u);
  for (int e = 0; e < 4; ++e) {
    EXPECT_EQ((*resumed)->history()[e].train_recon, (*straight)->history()[e].train_recon);
    EXPECT_EQ((*resumed)->history()[e].test_recon, (*straight)->history()[e].test_recon);
  }
  // A fresh trainer with another seed starts elsewhere.
  GoalTrainerConfig other = SmallConfig(4);
  other.seed = 2;
  auto different = GoalTrainer::Create(other, *dataset);
  ASSERT_TRUE(different.ok());
  EXPECT_NE((*different)->Parameters(), (*straight)->Parameters());
  // ... and refuses this checkpoint.
  const absl::Status refused = (*different)->LoadCheckpoint(checkpoint);
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(refused.message()), HasSubstr("another config"));
  EXPECT_EQ((*different)->LoadCheckpoint(TempPath("missing.pt")).code(),
            absl::StatusCode::kNotFound);
}

using ::samp::testing::CommandRun;

int CountLines(const std::string& path) {
  std::ifstream in(path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

TEST(TrainCommandTest, UsageErrorsExitTwo) {
  EXPECT_EQ(testing::RunTrain("").exit_status, 2);
  EXPECT_EQ(testing::RunTrain("motionnet").exit_status, 2);
  EXPECT_EQ(testing::RunTrain("goalnet --out=/tmp/x").exit_status, 2);
  const CommandRun bad = testing::RunTrain("goalnet --data=a --out=b --epochs=0");
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_THAT(bad.output, HasSubstr("GoalTrainerConfig.epochs"));
  EXPECT_EQ(testing::RunTrain("goalnet --data=a --out=b --seed=x").exit_status, 2);
  EXPECT_EQ(testing::RunTrain("goalnet --data=a --out=b --decoder_hidden=8,x").exit_status, 2);
  const CommandRun empty = testing::RunTrain("goalnet --data=a --out=b --condition_encoder=");
  EXPECT_EQ(empty.exit_status, 2);
  EXPECT_THAT(empty.output, HasSubstr("GoalTrainerConfig.architecture"));
  EXPECT_EQ(testing::RunTrain("--help").exit_status, 0);
}

TEST(TrainCommandTest, TrainsResumesAndExports) {
  static const std::string data = WriteDataset("command.sampds", 3, 1, 12);
  const std::string out = TempPath("command_out");
  std::filesystem::remove_all(out);
  EXPECT_EQ(testing::RunTrain("goalnet --data=" + TempPath("nothing.sampds") + " --out=" + out)
                .exit_status,
            1);
  // Smaller sizes than the authors' (the shipped default may be smaller).
  const std::string sizes =
      " --condition_encoder=64,16 --latent_size=2 --decoder_hidden=8 --encoder_hidden=8";
  const CommandRun run =
      testing::RunTrain("goalnet --data=" + data + " --out=" + out + " --epochs=2" + sizes);
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("goalnet epoch 2/2"));
  EXPECT_EQ(CountLines(out + "/losses.csv"), 3);
  auto net = model::GoalNet::Load(out + "/goalnet.safetensors");
  ASSERT_TRUE(net.ok()) << net.status();
  EXPECT_EQ((*net)->architecture().condition_encoder, (std::vector<int>{64, 16}));
  EXPECT_EQ((*net)->architecture().latent_size, 2);
  EXPECT_EQ((*net)->architecture().decoder_hidden, (std::vector<int>{8}));

  const CommandRun resumed = testing::RunTrain("goalnet --data=" + data + " --out=" + out +
                                               " --epochs=3 --resume" + sizes);
  ASSERT_EQ(resumed.exit_status, 0) << resumed.output;
  EXPECT_THAT(resumed.output, HasSubstr("resumed"));
  EXPECT_THAT(resumed.output, HasSubstr("goalnet epoch 3/3"));
  EXPECT_EQ(CountLines(out + "/losses.csv"), 4);
  // Another seed does not match the checkpoint.
  EXPECT_EQ(testing::RunTrain("goalnet --data=" + data + " --out=" + out +
                              " --epochs=4 --resume --seed=9")
                .exit_status,
            1);
}

}  // namespace
}  // namespace samp::training
