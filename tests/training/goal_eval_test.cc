#include "training/goal_eval.h"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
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

constexpr double kDegrees = 57.29577951308232;

std::string TempPath(const std::string& name) { return testing::TempPath("goal_eval_test", name); }

// Boxes with random grids and goals that vary per sample (position within
// the box, forward's yaw within +-60 degrees of +Z), the last `test_objects`
// held out.
std::string WriteDataset(const std::string& name, int train_objects, int test_objects,
                         int samples_per_object) {
  const std::string path = TempPath(name);
  auto writer = model::GoalDatasetWriter::Create(path);
  EXPECT_TRUE(writer.ok()) << writer.status();
  base::SeededRandom random(7);
  for (int o = 0; o < train_objects + test_objects; ++o) {
    const model::Split split = o < train_objects ? model::Split::kTrain : model::Split::kTest;
    auto object = (*writer)->AddObject("object" + std::to_string(o), split);
    EXPECT_TRUE(object.ok()) << object.status();
    for (int k = 0; k < samples_per_object; ++k) {
      std::vector<float> grid(FeatureLayout::kInteractionSize);
      for (int i = 0; i < FeatureLayout::kInteractionSize; ++i) {
        grid[i] = i % 4 == 3 ? (random.Uniform() < 0.4f ? 1.0f : 0.0f) : random.Uniform(-1, 1);
      }
      const float yaw = random.Uniform(-1.0f, 1.0f);
      const std::vector<float> goal = {random.Uniform(-0.3f, 0.3f),
                                       random.Uniform(0.1f, 0.5f),
                                       random.Uniform(-0.3f, 0.3f),
                                       std::sin(yaw),
                                       0.0f,
                                       std::cos(yaw)};
      EXPECT_TRUE((*writer)->AddSample(*object, geometry::Vec3::Ones(), grid, goal).ok());
    }
  }
  EXPECT_TRUE((*writer)->Finish().ok());
  return path;
}

const std::string& Dataset() {
  static const std::string path = WriteDataset("eval.sampds", 3, 2, 12);
  return path;
}

model::GoalNetArchitecture SmallArchitecture() {
  model::GoalNetArchitecture architecture;
  architecture.condition_encoder = {32, 8};
  architecture.latent_size = 3;
  architecture.decoder_hidden = {8};
  return architecture;
}

std::unique_ptr<const model::GoalNet> RandomNet(uint64_t seed) {
  auto net = model::GoalNet::Random(SmallArchitecture(), seed);
  EXPECT_TRUE(net.ok()) << net.status();
  return std::move(net).value();
}

// `net` with its weights changed by `edit`.
std::unique_ptr<const model::GoalNet> Edited(
    const model::GoalNet& net,
    const std::function<void(model::GoalNetWeights*, model::GoalNetNormalization*)>& edit) {
  model::GoalNetWeights weights = net.weights();
  model::GoalNetNormalization normalization = net.normalization();
  edit(&weights, &normalization);
  auto edited = model::GoalNet::Create(net.architecture(), weights, normalization);
  EXPECT_TRUE(edited.ok()) << edited.status();
  return std::move(edited).value();
}

double Angle(const float* a, const float* b) {
  const Eigen::Vector3d u(a[0], a[1], a[2]), v(b[0], b[1], b[2]);
  return std::atan2(u.cross(v).norm(), u.dot(v)) * kDegrees;
}

std::unique_ptr<const model::GoalDatasetReader> Open(const std::string& path) {
  auto reader = model::GoalDatasetReader::Open(path);
  EXPECT_TRUE(reader.ok()) << reader.status();
  return std::move(reader).value();
}

void ExpectFinite(const GoalEvalReport& r) {
  for (double v : {r.best_position_cm, r.best_angle_deg, r.mean_position_cm, r.mean_angle_deg,
                   r.apd_position_cm, r.apd_angle_deg, r.gt_apd_position_cm, r.gt_apd_angle_deg}) {
    EXPECT_TRUE(std::isfinite(v)) << v;
  }
}

TEST(GoalEvalTest, ConstantGoalGivesTheExactErrors) {
  const auto reader = Open(Dataset());
  // A last decoder layer of zeros outputs goal_mean for every z and grid.
  const std::array<float, 6> constant = {0.05f, 0.3f, -0.1f, 0.6f, 0.0f, 0.8f};
  const auto net =
      Edited(*RandomNet(3), [&](model::GoalNetWeights* w, model::GoalNetNormalization* n) {
        w->decoder.back().weight.setZero();
        w->decoder.back().bias.setZero();
        for (int i = 0; i < 6; ++i) n->goal_mean[i] = constant[i];
      });
  const absl::StatusOr<GoalEvalReport> report = EvaluateGoalNet(*net, *reader, {});
  ASSERT_TRUE(report.ok()) << report.status();

  // The figures computed here straight from the file.
  double position = 0, angle = 0;
  int test = 0;
  std::vector<std::vector<std::array<float, 6>>> truths(reader->objects().size());
  for (uint64_t s = 0; s < reader->sample_count(); ++s) {
    model::GoalSample sample;
    ASSERT_TRUE(reader->ReadSample(s, &sample).ok());
    if (reader->objects()[sample.object].split != model::Split::kTest) continue;
    ++test;
    const Eigen::Vector3d d(sample.goal[0] - constant[0], sample.goal[1] - constant[1],
                            sample.goal[2] - constant[2]);
    position += 100 * d.norm();
    angle += Angle(sample.goal.data() + 3, constant.data() + 3);
    truths[sample.object].push_back(sample.goal);
  }
  double gt_position = 0, gt_angle = 0;
  int objects = 0;
  for (const auto& goals : truths) {
    if (goals.empty()) continue;
    ++objects;
    double p = 0, a = 0;
    int pairs = 0;
    for (size_t i = 0; i < goals.size(); ++i) {
      for (size_t j = i + 1; j < goals.size(); ++j, ++pairs) {
        p += 100 * Eigen::Vector3d(goals[i][0] - goals[j][0], goals[i][1] - goals[j][1],
                                   goals[i][2] - goals[j][2])
                       .norm();
        a += Angle(goals[i].data() + 3, goals[j].data() + 3);
      }
    }
    gt_position += p / pairs;
    gt_angle += a / pairs;
  }
  ASSERT_EQ(test, 24);
  ASSERT_EQ(objects, 2);
  EXPECT_EQ(report->goals, 24u);
  EXPECT_EQ(report->objects, 2);
  EXPECT_EQ(report->samples, 10);
  EXPECT_NEAR(report->best_position_cm, position / test, 1e-4);
  EXPECT_NEAR(report->mean_position_cm, position / test, 1e-4);
  EXPECT_NEAR(report->best_angle_deg, angle / test, 1e-3);
  EXPECT_NEAR(report->mean_angle_deg, angle / test, 1e-3);
  EXPECT_EQ(report->apd_position_cm, 0);
  EXPECT_EQ(report->apd_angle_deg, 0);
  EXPECT_NEAR(report->gt_apd_position_cm, gt_position / objects, 1e-4);
  EXPECT_NEAR(report->gt_apd_angle_deg, gt_angle / objects, 1e-3);
  EXPECT_GT(report->gt_apd_position_cm, 1);
  EXPECT_GT(report->gt_apd_angle_deg, 1);
}

TEST(GoalEvalTest, DiversityComesOnlyFromTheLatent) {
  const auto reader = Open(Dataset());
  const auto random_net = RandomNet(5);
  // The decoder's input is [z; cond]: zero columns for z make it ignore z.
  const int latent = random_net->architecture().latent_size;
  const auto ignores_z =
      Edited(*random_net, [&](model::GoalNetWeights* w, model::GoalNetNormalization*) {
        w->decoder.front().weight.leftCols(latent).setZero();
      });
  const auto degenerate = EvaluateGoalNet(*ignores_z, *reader, {});
  ASSERT_TRUE(degenerate.ok()) << degenerate.status();
  ExpectFinite(*degenerate);
  // Up to float rounding: the batched product may round columns differently.
  EXPECT_LT(degenerate->apd_position_cm, 1e-3);
  EXPECT_LT(degenerate->apd_angle_deg, 1e-3);
  EXPECT_NEAR(degenerate->best_position_cm, degenerate->mean_position_cm, 1e-3);

  const auto diverse = EvaluateGoalNet(*random_net, *reader, {});
  ASSERT_TRUE(diverse.ok()) << diverse.status();
  ExpectFinite(*diverse);
  EXPECT_GT(diverse->apd_position_cm, 0.1);
  EXPECT_GT(diverse->apd_angle_deg, 0.1);
  // The nearest of ten is nearer than their mean.
  EXPECT_LT(diverse->best_position_cm, diverse->mean_position_cm);
  // The ground truth does not depend on the network.
  EXPECT_EQ(diverse->gt_apd_position_cm, degenerate->gt_apd_position_cm);
  EXPECT_EQ(diverse->gt_apd_angle_deg, degenerate->gt_apd_angle_deg);

  // More draws find a nearer goal; sigma 0 draws z = 0 only.
  GoalEvalConfig many;
  many.samples = 200;
  const auto best_of_many = EvaluateGoalNet(*random_net, *reader, many);
  ASSERT_TRUE(best_of_many.ok());
  EXPECT_LT(best_of_many->best_position_cm, diverse->best_position_cm);
  GoalEvalConfig mean_code;
  mean_code.sigma = 0;
  const auto at_zero = EvaluateGoalNet(*random_net, *reader, mean_code);
  ASSERT_TRUE(at_zero.ok());
  EXPECT_LT(at_zero->apd_position_cm, 1e-3);
}

TEST(GoalEvalTest, TheSeedDecides) {
  const auto reader = Open(Dataset());
  const auto net = RandomNet(5);
  GoalEvalConfig config;
  const auto a = EvaluateGoalNet(*net, *reader, config);
  const auto b = EvaluateGoalNet(*net, *reader, config);
  config.seed = 2;
  const auto c = EvaluateGoalNet(*net, *reader, config);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->best_position_cm, b->best_position_cm);
  EXPECT_EQ(a->apd_angle_deg, b->apd_angle_deg);
  EXPECT_NE(a->best_position_cm, c->best_position_cm);
}

TEST(GoalEvalTest, Errors) {
  const auto reader = Open(Dataset());
  const auto net = RandomNet(5);
  GoalEvalConfig config;
  config.samples = 1;
  absl::StatusOr<GoalEvalReport> report = EvaluateGoalNet(*net, *reader, config);
  EXPECT_EQ(report.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(report.status().message()), HasSubstr("GoalEvalConfig.samples"));
  config.samples = 10;
  config.sigma = -1;
  report = EvaluateGoalNet(*net, *reader, config);
  EXPECT_THAT(std::string(report.status().message()), HasSubstr("GoalEvalConfig.sigma"));
  const auto train_only = Open(WriteDataset("train_only.sampds", 2, 0, 3));
  report = EvaluateGoalNet(*net, *train_only, {});
  EXPECT_EQ(report.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(report.status().message()), HasSubstr("no test-split samples"));
}

TEST(GoalEvalTest, TableHasThePapersFigures) {
  GoalEvalReport report;
  report.samples = 10;
  report.objects = 7;
  report.goals = 2800;
  report.best_position_cm = 12.345;
  report.apd_angle_deg = 8.5;
  const std::string table = FormatGoalEvalReport(report);
  EXPECT_THAT(table, HasSubstr("7 objects, 2800 goals"));
  EXPECT_THAT(table,
              HasSubstr("| error, best of 10 (position / forward angle) | 12.35 cm / 0.00 deg"
                        " | 6.04 cm / 2.29 deg |"));
  EXPECT_THAT(table, HasSubstr("| 0.00 cm / 8.50 deg | 16.42 cm / 41.27 deg |"));
  EXPECT_THAT(table, HasSubstr("16.18 cm / 90.23 deg"));
}

using ::samp::testing::CommandRun;

TEST(EvaluateCommandTest, UsageErrorsExitTwoNamingTheFlag) {
  testing::ExpectUsageError("evaluate-goalnet --data=a", "--model");
  testing::ExpectUsageError("evaluate-goalnet --model=a", "--data");
  testing::ExpectUsageError("evaluate-goalnet --model=a --data=b --samples=1", "--samples");
  testing::ExpectUsageError("evaluate-goalnet --model=a --data=b --samples=x", "--samples=x");
  testing::ExpectUsageError("evaluate-goalnet --model=a --data=b --seed", "--seed");
  testing::ExpectUsageError("evaluate-goalnet --model=a --data=b --epochs=3", "--epochs=3");
}

TEST(EvaluateCommandTest, EvaluatesATrainedModel) {
  const std::string out = TempPath("trained");
  std::filesystem::remove_all(out);
  const CommandRun trained = testing::RunTrain(
      "goalnet --data=" + Dataset() + " --out=" + out +
      " --epochs=3 --condition_encoder=32,8 --decoder_hidden=8 --encoder_hidden=8");
  ASSERT_EQ(trained.exit_status, 0) << trained.output;
  const std::string model = out + "/goalnet.safetensors";

  const CommandRun run = testing::RunTrain("evaluate-goalnet --model=" + model +
                                           " --data=" + Dataset() + " --samples=4");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("2 objects, 24 goals, 4 goals drawn"));
  EXPECT_THAT(run.output, HasSubstr("| error, best of 4 (position / forward angle) |"));
  EXPECT_THAT(run.output, HasSubstr("APD-pos / APD-rot, ground truth"));
  EXPECT_THAT(run.output, ::testing::Not(HasSubstr("nan")));
  // The command prints what the library computes.
  auto net = model::GoalNet::Load(model);
  ASSERT_TRUE(net.ok()) << net.status();
  GoalEvalConfig config;
  config.samples = 4;
  const auto report = EvaluateGoalNet(**net, *Open(Dataset()), config);
  ASSERT_TRUE(report.ok()) << report.status();
  ExpectFinite(*report);
  EXPECT_THAT(run.output, HasSubstr(FormatGoalEvalReport(*report)));

  // A missing model or dataset is a run error.
  EXPECT_EQ(
      testing::RunTrain("evaluate-goalnet --model=" + TempPath("none") + " --data=" + Dataset())
          .exit_status,
      1);
  const CommandRun no_data =
      testing::RunTrain("evaluate-goalnet --model=" + model + " --data=" + TempPath("none.sampds"));
  EXPECT_EQ(no_data.exit_status, 1);
  EXPECT_THAT(no_data.output, HasSubstr("none.sampds"));
}

}  // namespace
}  // namespace samp::training
