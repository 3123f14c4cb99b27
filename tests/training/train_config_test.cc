#include "training/train_config.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/model/dataset.h"
#include "core/model/feature_layout.h"
#include "core/model/goal_net.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/support/command_run.h"
#include "tests/training/training_test_support.h"

namespace samp::training {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string TempPath(const std::string& name) {
  return testing::TempPath("train_config_test", name);
}

std::string WriteFile(const std::string& name, const std::string& text) {
  return testing::WriteFile("train_config_test", name, text);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void ExpectEqual(const GoalTrainerConfig& a, const GoalTrainerConfig& b) {
  EXPECT_EQ(a.architecture.interaction_size, b.architecture.interaction_size);
  EXPECT_EQ(a.architecture.condition_encoder, b.architecture.condition_encoder);
  EXPECT_EQ(a.architecture.latent_size, b.architecture.latent_size);
  EXPECT_EQ(a.architecture.decoder_hidden, b.architecture.decoder_hidden);
  EXPECT_EQ(a.architecture.goal_size, b.architecture.goal_size);
  EXPECT_EQ(a.architecture.activation, b.architecture.activation);
  EXPECT_EQ(a.encoder_hidden, b.encoder_hidden);
  EXPECT_EQ(a.epochs, b.epochs);
  EXPECT_EQ(a.batch_size, b.batch_size);
  EXPECT_EQ(a.learning_rate, b.learning_rate);  // bit for bit
  EXPECT_EQ(a.kl_weight, b.kl_weight);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.progress_every, b.progress_every);
}

void ExpectEqual(const MotionTrainerConfig& a, const MotionTrainerConfig& b) {
  EXPECT_EQ(a.architecture.state_size, b.architecture.state_size);
  EXPECT_EQ(a.architecture.interaction_size, b.architecture.interaction_size);
  EXPECT_EQ(a.architecture.latent_size, b.architecture.latent_size);
  EXPECT_EQ(a.architecture.experts, b.architecture.experts);
  EXPECT_EQ(a.architecture.interaction_encoder, b.architecture.interaction_encoder);
  EXPECT_EQ(a.architecture.gating_hidden, b.architecture.gating_hidden);
  EXPECT_EQ(a.architecture.expert_hidden, b.architecture.expert_hidden);
  EXPECT_EQ(a.architecture.interaction_encoder_activation,
            b.architecture.interaction_encoder_activation);
  EXPECT_EQ(a.architecture.gating_activation, b.architecture.gating_activation);
  EXPECT_EQ(a.architecture.expert_activation, b.architecture.expert_activation);
  EXPECT_EQ(a.encoder_state_hidden, b.encoder_state_hidden);
  EXPECT_EQ(a.encoder_interaction_hidden, b.encoder_interaction_hidden);
  EXPECT_EQ(a.epochs, b.epochs);
  EXPECT_EQ(a.batch_size, b.batch_size);
  EXPECT_EQ(a.rollout_length, b.rollout_length);
  EXPECT_EQ(a.learning_rate, b.learning_rate);
  EXPECT_EQ(a.final_learning_rate_share, b.final_learning_rate_share);
  EXPECT_EQ(a.kl_weight, b.kl_weight);
  EXPECT_EQ(a.sampling_start_epoch, b.sampling_start_epoch);
  EXPECT_EQ(a.sampling_full_epoch, b.sampling_full_epoch);
  EXPECT_EQ(a.max_windows_per_epoch, b.max_windows_per_epoch);
  EXPECT_EQ(a.max_test_frames, b.max_test_frames);
  EXPECT_EQ(a.threads, b.threads);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.progress_every, b.progress_every);
}

// Every field away from its default (and still valid).
GoalTrainerConfig OddGoalConfig() {
  GoalTrainerConfig c;
  c.architecture.condition_encoder = {100, 30};
  c.architecture.latent_size = 5;
  c.architecture.decoder_hidden = {};
  c.architecture.activation = nn::Activation::kElu;
  c.encoder_hidden = {7};
  c.epochs = 17;
  c.batch_size = 5;
  c.learning_rate = 0.1 + 0.2;  // not a short decimal: the text must keep every bit
  c.kl_weight = 1.0 / 3;
  c.seed = 18446744073709551615u;  // the largest uint64
  c.progress_every = 3;
  return c;
}

MotionTrainerConfig OddMotionConfig() {
  MotionTrainerConfig c;
  c.architecture.latent_size = 9;
  c.architecture.experts = 3;
  c.architecture.interaction_encoder = {40, 20};
  c.architecture.gating_hidden = {};
  c.architecture.expert_hidden = {33};
  c.architecture.interaction_encoder_activation = nn::Activation::kRelu;
  c.architecture.gating_activation = nn::Activation::kLinear;
  c.architecture.expert_activation = nn::Activation::kRelu;
  c.encoder_state_hidden = {64};
  c.encoder_interaction_hidden = {32, 16};
  c.epochs = 12;
  c.batch_size = 4;
  c.rollout_length = 7;
  c.learning_rate = 1e-4 / 3;
  c.final_learning_rate_share = 0.7;
  c.kl_weight = 0.25;
  c.sampling_start_epoch = 2;
  c.sampling_full_epoch = 5;
  c.max_windows_per_epoch = 11;
  c.max_test_frames = 13;
  c.threads = 2;
  c.seed = 77;
  c.progress_every = 4;
  return c;
}

TEST(TrainConfigTest, GoalConfigRoundTrips) {
  const GoalTrainerConfig odd = OddGoalConfig();
  ASSERT_TRUE(odd.Validate().ok()) << odd.Validate();
  const std::string json = GoalTrainerConfigJson(odd);
  EXPECT_THAT(json, HasSubstr("\"activation\": \"elu\""));
  EXPECT_THAT(json, HasSubstr("\"trainer\": \"goalnet\""));
  const absl::StatusOr<GoalTrainerConfig> read = ParseGoalTrainerConfig(json, "odd.json");
  ASSERT_TRUE(read.ok()) << read.status();
  ExpectEqual(*read, odd);
  EXPECT_EQ(GoalTrainerConfigJson(*read), json);

  const std::string path = TempPath("odd_goal.json");
  ASSERT_TRUE(WriteFileAtomically(path, json).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  const absl::StatusOr<GoalTrainerConfig> from_file = ReadGoalTrainerConfig(path);
  ASSERT_TRUE(from_file.ok()) << from_file.status();
  ExpectEqual(*from_file, odd);
}

TEST(TrainConfigTest, MotionConfigRoundTrips) {
  const MotionTrainerConfig odd = OddMotionConfig();
  ASSERT_TRUE(odd.Validate().ok()) << odd.Validate();
  const std::string json = MotionTrainerConfigJson(odd);
  EXPECT_THAT(json, HasSubstr("\"gating_activation\": \"linear\""));
  const absl::StatusOr<MotionTrainerConfig> read = ParseMotionTrainerConfig(json, "odd.json");
  ASSERT_TRUE(read.ok()) << read.status();
  ExpectEqual(*read, odd);
  EXPECT_EQ(MotionTrainerConfigJson(*read), json);
}

TEST(TrainConfigTest, MissingKeysKeepTheDefaults) {
  const absl::StatusOr<GoalTrainerConfig> empty = ParseGoalTrainerConfig("{}", "empty.json");
  ASSERT_TRUE(empty.ok()) << empty.status();
  ExpectEqual(*empty, GoalTrainerConfig());

  const absl::StatusOr<GoalTrainerConfig> some =
      ParseGoalTrainerConfig(R"({"epochs": 7, "architecture": {"latent_size": 4}})", "some.json");
  ASSERT_TRUE(some.ok()) << some.status();
  GoalTrainerConfig expected;
  expected.epochs = 7;
  expected.architecture.latent_size = 4;
  ExpectEqual(*some, expected);

  const absl::StatusOr<MotionTrainerConfig> motion =
      ParseMotionTrainerConfig(R"({"trainer": "motionnet", "threads": 3})", "m.json");
  ASSERT_TRUE(motion.ok()) << motion.status();
  MotionTrainerConfig expected_motion;
  expected_motion.threads = 3;
  ExpectEqual(*motion, expected_motion);
}

// The message of parsing `json` as a GoalNet config named "bad.json".
std::string GoalError(const std::string& json) {
  const absl::StatusOr<GoalTrainerConfig> read = ParseGoalTrainerConfig(json, "bad.json");
  EXPECT_FALSE(read.ok()) << json;
  if (read.ok()) return "";
  EXPECT_EQ(read.status().code(), absl::StatusCode::kInvalidArgument) << json;
  EXPECT_THAT(std::string(read.status().message()), StartsWith("bad.json: ")) << json;
  return std::string(read.status().message());
}

TEST(TrainConfigTest, ErrorsNameTheFileAndTheKey) {
  // Unknown keys, at the top and nested: a typo is not ignored.
  EXPECT_THAT(GoalError(R"({"epoch": 5})"), HasSubstr("key \"epoch\" is not a config field"));
  EXPECT_THAT(GoalError(R"({"architecture": {"latnet_size": 5}})"),
              HasSubstr("key \"architecture.latnet_size\" is not a config field"));
  // Wrong types.
  EXPECT_THAT(GoalError(R"({"epochs": "10"})"),
              HasSubstr("key \"epochs\" must be an integer, got a string"));
  EXPECT_THAT(GoalError(R"({"epochs": 2.5})"), HasSubstr("key \"epochs\" must be an integer"));
  EXPECT_THAT(GoalError(R"({"learning_rate": true})"),
              HasSubstr("key \"learning_rate\" must be a number, got a boolean"));
  EXPECT_THAT(GoalError(R"({"encoder_hidden": 8})"),
              HasSubstr("key \"encoder_hidden\" must be an array of integers"));
  EXPECT_THAT(GoalError(R"({"architecture": {"decoder_hidden": [8, "x"]}})"),
              HasSubstr("key \"architecture.decoder_hidden[1]\" must be an integer"));
  EXPECT_THAT(GoalError(R"({"architecture": {"activation": "tanh"}})"),
              HasSubstr("key \"architecture.activation\" activation \"tanh\" is not one of"));
  EXPECT_THAT(GoalError(R"({"architecture": [1]})"),
              HasSubstr("key \"architecture\" must be an object, got an array"));
  EXPECT_THAT(GoalError(R"({"seed": -1})"),
              HasSubstr("key \"seed\" must be a non-negative integer, got -1"));
  // Beyond the field's type, then beyond the config's limits (Validate).
  EXPECT_THAT(GoalError(R"({"batch_size": 3000000000})"),
              HasSubstr("key \"batch_size\" is 3000000000, out of the range"));
  EXPECT_THAT(GoalError(R"({"epochs": 0})"),
              HasSubstr("bad.json: GoalTrainerConfig.epochs: must be in [1, 100000], got 0"));
  EXPECT_THAT(GoalError(R"({"architecture": {"goal_size": 5}})"),
              HasSubstr("GoalTrainerConfig.architecture.goal_size"));
  // Not JSON (with the position), not an object, a repeated key, the other
  // trainer's file.
  EXPECT_THAT(GoalError("{\n  \"epochs\": 5,\n  \"seed\": }\n"),
              HasSubstr("is not valid JSON: parse error at line 3, column"));
  EXPECT_THAT(GoalError("[1, 2]"), HasSubstr("must be a JSON object, got an array"));
  EXPECT_THAT(GoalError(R"({"epochs": 5, "epochs": 6})"), HasSubstr("repeats the key \"epochs\""));
  EXPECT_THAT(GoalError(R"({"trainer": "motionnet"})"),
              HasSubstr("key \"trainer\" is \"motionnet\": this is not a goalnet config"));
  EXPECT_THAT(GoalError(MotionTrainerConfigJson(MotionTrainerConfig())),
              HasSubstr("this is not a goalnet config"));

  const absl::StatusOr<MotionTrainerConfig> motion =
      ParseMotionTrainerConfig(R"({"epochs": 10, "sampling_full_epoch": 5})", "m.json");
  ASSERT_FALSE(motion.ok());
  EXPECT_THAT(std::string(motion.status().message()),
              HasSubstr("m.json: MotionTrainerConfig.sampling_full_epoch"));
  const absl::StatusOr<MotionTrainerConfig> typo =
      ParseMotionTrainerConfig(R"({"architecture": {"expert": 4}})", "m.json");
  ASSERT_FALSE(typo.ok());
  EXPECT_THAT(std::string(typo.status().message()),
              HasSubstr("key \"architecture.expert\" is not a config field"));
}

TEST(TrainConfigTest, FileErrors) {
  const absl::StatusOr<GoalTrainerConfig> missing = ReadGoalTrainerConfig(TempPath("none.json"));
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("none.json"));

  const std::string big = WriteFile("big.json", "{" + std::string(kMaxConfigFileBytes, ' ') + "}");
  const absl::StatusOr<GoalTrainerConfig> too_big = ReadGoalTrainerConfig(big);
  EXPECT_EQ(too_big.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(too_big.status().message()), HasSubstr("more than the limit"));

  const std::string typo = WriteFile("typo.json", R"({"kl_wieght": 0.5})");
  const absl::StatusOr<MotionTrainerConfig> read = ReadMotionTrainerConfig(typo);
  EXPECT_THAT(std::string(read.status().message()),
              HasSubstr(typo + ": key \"kl_wieght\" is not a config field"));
}

TEST(TrainConfigTest, ShippedConfigsParseAndTheDefaultsAreTheStructs) {
  const std::string dir = SAMP_TRAIN_CONFIGS;
  const absl::StatusOr<GoalTrainerConfig> goal =
      ReadGoalTrainerConfig(dir + "/goalnet-default.json");
  ASSERT_TRUE(goal.ok()) << goal.status();
  ExpectEqual(*goal, GoalTrainerConfig());
  // Written by the writer: the file is the canonical text.
  EXPECT_EQ(ReadText(dir + "/goalnet-default.json"), GoalTrainerConfigJson(GoalTrainerConfig()));

  const absl::StatusOr<MotionTrainerConfig> full =
      ReadMotionTrainerConfig(dir + "/motionnet-full.json");
  ASSERT_TRUE(full.ok()) << full.status();
  ExpectEqual(*full, MotionTrainerConfig());
  EXPECT_EQ(ReadText(dir + "/motionnet-full.json"), MotionTrainerConfigJson(MotionTrainerConfig()));

  // Every shipped file is a valid config of the trainer its name starts with.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".json") continue;
    ++files;
    if (name.rfind("goalnet", 0) == 0) {
      EXPECT_TRUE(ReadGoalTrainerConfig(entry.path().string()).ok()) << name;
    } else if (name.rfind("motionnet", 0) == 0) {
      const absl::StatusOr<MotionTrainerConfig> config =
          ReadMotionTrainerConfig(entry.path().string());
      EXPECT_TRUE(config.ok()) << name << ": " << config.status();
    } else {
      ADD_FAILURE() << name << " names neither trainer";
    }
  }
  EXPECT_GE(files, 2);
}

// A tiny GoalNet dataset: 2 training objects, 1 test object.
std::string WriteGoalDataset(const std::string& name) {
  const std::string path = TempPath(name);
  auto writer = model::GoalDatasetWriter::Create(path);
  EXPECT_TRUE(writer.ok()) << writer.status();
  for (int o = 0; o < 3; ++o) {
    auto object = (*writer)->AddObject("object" + std::to_string(o),
                                       o < 2 ? model::Split::kTrain : model::Split::kTest);
    EXPECT_TRUE(object.ok()) << object.status();
    for (int k = 0; k < 6; ++k) {
      std::vector<float> grid(model::FeatureLayout::kInteractionSize);
      for (size_t i = 0; i < grid.size(); ++i) {
        grid[i] = i % 4 == 3 ? static_cast<float>((i / 4 + o + k) % 2) : 0.01f * (i % 7) + 0.1f * k;
      }
      const float a = 0.2f * o + 0.05f * k;
      const std::vector<float> goal = {0.1f * k, 0.4f + 0.01f * o, 0.2f, std::sin(a),
                                       0,        std::cos(a)};
      EXPECT_TRUE((*writer)->AddSample(*object, geometry::Vec3(1, 1, 1), grid, goal).ok());
    }
  }
  auto summary = (*writer)->Finish();
  EXPECT_TRUE(summary.ok()) << summary.status();
  return path;
}

TEST(TrainConfigCommandTest, FlagsOverrideTheFileAndTheOutputRecordsTheConfig) {
  GoalTrainerConfig small;
  small.architecture.condition_encoder = {32, 8};
  small.architecture.decoder_hidden = {8};
  small.encoder_hidden = {8};
  small.epochs = 50;
  small.batch_size = 4;
  small.kl_weight = 0.5;
  const std::string config = WriteFile("small_goal.json", GoalTrainerConfigJson(small));
  const std::string data = WriteGoalDataset("goal.sampds");
  const std::string out = TempPath("goal_out");
  std::filesystem::remove_all(out);

  const ::samp::testing::CommandRun run = testing::RunTrain(
      "goalnet --config=" + config + " --data=" + data + " --out=" + out + " --epochs=2 --seed=5");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  const absl::StatusOr<GoalTrainerConfig> recorded = ReadGoalTrainerConfig(out + "/config.json");
  ASSERT_TRUE(recorded.ok()) << recorded.status();
  GoalTrainerConfig expected = small;
  expected.epochs = 2;  // the flags win over the file
  expected.seed = 5;
  ExpectEqual(*recorded, expected);
  EXPECT_FALSE(std::filesystem::exists(out + "/config.json.partial"));
  EXPECT_TRUE(std::filesystem::exists(out + "/losses.png"));
  auto net = model::GoalNet::Load(out + "/goalnet.safetensors");
  ASSERT_TRUE(net.ok()) << net.status();
  EXPECT_EQ((*net)->architecture().condition_encoder, (std::vector<int>{32, 8}));

  // Resumed to 3 epochs: the record follows.
  const ::samp::testing::CommandRun resumed =
      testing::RunTrain("goalnet --config=" + out + "/config.json --data=" + data +
                        " --out=" + out + " --epochs=3 --resume");
  ASSERT_EQ(resumed.exit_status, 0) << resumed.output;
  const absl::StatusOr<GoalTrainerConfig> after = ReadGoalTrainerConfig(out + "/config.json");
  ASSERT_TRUE(after.ok()) << after.status();
  EXPECT_EQ(after->epochs, 3);
  EXPECT_EQ(after->seed, 5u);
}

TEST(TrainConfigCommandTest, ConfigErrorsExitTwo) {
  const std::string typo = WriteFile("typo_goal.json", R"({"epcohs": 3})");
  const ::samp::testing::CommandRun bad =
      testing::RunTrain("goalnet --config=" + typo + " --data=a --out=" + TempPath("never"));
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_THAT(bad.output, HasSubstr("key \"epcohs\" is not a config field"));
  EXPECT_FALSE(std::filesystem::exists(TempPath("never")));

  const ::samp::testing::CommandRun missing =
      testing::RunTrain("goalnet --config=" + TempPath("absent.json") + " --data=a --out=b");
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_THAT(missing.output, HasSubstr("absent.json"));

  // The other trainer's file, and a flag that makes the file's config invalid.
  const std::string goal_file = std::string(SAMP_TRAIN_CONFIGS) + "/goalnet-default.json";
  const ::samp::testing::CommandRun other =
      testing::RunTrain("motionnet --config=" + goal_file + " --data=a --out=b");
  EXPECT_EQ(other.exit_status, 2);
  EXPECT_THAT(other.output, HasSubstr("not a motionnet config"));
  const ::samp::testing::CommandRun invalid =
      testing::RunTrain("motionnet --config=" + std::string(SAMP_TRAIN_CONFIGS) +
                        "/motionnet-full.json" + " --data=a --out=b --learning_rate=2");
  EXPECT_EQ(invalid.exit_status, 2);
  EXPECT_THAT(invalid.output, HasSubstr("MotionTrainerConfig.learning_rate"));
  EXPECT_EQ(testing::RunTrain("motionnet --data=a --out=b --batch_size=x").exit_status, 2);
  EXPECT_EQ(testing::RunTrain("motionnet --out=b").exit_status, 2);
  // A valid command line whose dataset does not exist fails in the trainer.
  const ::samp::testing::CommandRun no_data =
      testing::RunTrain("motionnet --data=" + TempPath("absent.sampds") +
                        " --out=" + TempPath("motion_out") + " --max_windows_per_epoch=1");
  EXPECT_EQ(no_data.exit_status, 1) << no_data.output;
}

}  // namespace
}  // namespace samp::training
