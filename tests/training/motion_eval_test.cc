#include "training/motion_eval.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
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

namespace samp::training {
namespace {

using model::FeatureLayout;
using ::testing::HasSubstr;

constexpr int kRootX = FeatureLayout::kTrajectory.At(FeatureLayout::kCurrentSample,
                                                     FeatureLayout::kTrajectoryPosition);
constexpr int kPoseSize = FeatureLayout::kPose.size();

std::string TempPath(const std::string& name) {
  return testing::TempPath("motion_eval_test", name);
}

struct ClipSpec {
  int frames;
  bool turning;  // TurningWalk (idle -> walk -> sit labels), else YawingRestPose (walk)
  model::Split split;
};

// Sequences of training pairs from the hand-built test clips, an object
// per sequence (the split is by object), no interaction grid.
std::string WriteDataset(const std::string& name, const std::vector<ClipSpec>& specs) {
  const std::string path = TempPath(name);
  const skeleton::Skeleton body = *skeleton::Skeleton::Create();
  auto writer = model::MotionDatasetWriter::Create(path);
  EXPECT_TRUE(writer.ok()) << writer.status();
  std::array<float, FeatureLayout::kMotionSize> x, y;
  std::array<float, FeatureLayout::kInteractionSize> empty;
  model::FillEmptyInteraction(absl::MakeSpan(empty));
  for (size_t s = 0; s < specs.size(); ++s) {
    const clip::Clip clip = specs[s].turning
                                ? model::testing::TurningWalk(body, specs[s].frames)
                                : model::testing::YawingRestPose(body, specs[s].frames);
    EXPECT_TRUE((*writer)
                    ->BeginSequence("clip" + std::to_string(s), "object" + std::to_string(s),
                                    specs[s].split)
                    .ok());
    for (size_t t = 0; t + 1 < clip.frames.size(); ++t) {
      EXPECT_TRUE(model::EncodeTrainingPair(clip, t, absl::MakeSpan(x), absl::MakeSpan(y)).ok());
      EXPECT_TRUE((*writer)->AddFrame(x, y, empty).ok());
    }
  }
  EXPECT_TRUE((*writer)->Finish().ok());
  return path;
}

const std::string& Dataset() {
  static const std::string path = WriteDataset("eval.sampds", {{50, true, model::Split::kTrain},
                                                               {31, false, model::Split::kTrain},
                                                               {41, true, model::Split::kTest},
                                                               {21, false, model::Split::kTest}});
  return path;
}

std::unique_ptr<const model::MotionDatasetReader> Open(const std::string& path) {
  auto reader = model::MotionDatasetReader::Open(path);
  EXPECT_TRUE(reader.ok()) << reader.status();
  return std::move(reader).value();
}

struct Frames {
  std::vector<model::MotionFrame> train, test;
};

Frames ReadAll(const model::MotionDatasetReader& reader) {
  Frames frames;
  for (const model::MotionSequence& sequence : reader.sequences()) {
    for (uint64_t f = 0; f < sequence.frame_count; ++f) {
      model::MotionFrame frame;
      EXPECT_TRUE(reader.ReadFrame(sequence.first_frame + f, &frame).ok());
      (sequence.split == model::Split::kTrain ? frames.train : frames.test).push_back(frame);
    }
  }
  return frames;
}

model::MotionNetArchitecture SmallArchitecture() {
  model::MotionNetArchitecture architecture;
  architecture.latent_size = 8;
  architecture.experts = 2;
  architecture.interaction_encoder = {16};
  architecture.gating_hidden = {16};
  architecture.expert_hidden = {32, 32};
  return architecture;
}

// `net` with its weights and statistics changed by `edit`.
std::unique_ptr<const model::MotionNet> Edited(
    const model::MotionNet& net,
    const std::function<void(model::MotionNetWeights*, model::MotionNetNormalization*)>& edit) {
  model::MotionNetWeights weights = net.weights();
  model::MotionNetNormalization normalization = net.normalization();
  edit(&weights, &normalization);
  auto edited = model::MotionNet::Create(net.architecture(), weights, normalization);
  EXPECT_TRUE(edited.ok()) << edited.status();
  return std::move(edited).value();
}

// A random network normalised with the dataset's statistics, so that its
// outputs are of the data's size; its last layer scaled by `output_scale`.
std::unique_ptr<const model::MotionNet> RandomNet(const model::MotionDatasetReader& reader,
                                                  uint64_t seed, float output_scale = 1) {
  auto net = model::MotionNet::Random(SmallArchitecture(), seed);
  EXPECT_TRUE(net.ok()) << net.status();
  const model::MotionStats& stats = reader.stats();
  auto vector = [](const std::vector<float>& v) {
    return nn::Vector(Eigen::Map<const nn::Vector>(v.data(), static_cast<int>(v.size())));
  };
  return Edited(**net, [&](model::MotionNetWeights* w, model::MotionNetNormalization* n) {
    n->x_mean = vector(stats.x.mean);
    n->x_std = vector(stats.x.stddev);
    n->y_mean = vector(stats.y.mean);
    n->y_std = vector(stats.y.stddev);
    n->i_mean = vector(stats.interaction.mean);
    n->i_std = vector(stats.interaction.stddev);
    w->prediction.back().stacked_weight *= output_scale;
    w->prediction.back().biases *= output_scale;
  });
}

// A network whose Y is `y` whatever its inputs: a zero last layer gives
// Y_n = 0, so Y = y_mean.
std::unique_ptr<const model::MotionNet> ConstantNet(const std::array<float, 647>& y) {
  auto net = model::MotionNet::Random(SmallArchitecture(), 3);
  EXPECT_TRUE(net.ok()) << net.status();
  return Edited(**net, [&](model::MotionNetWeights* w, model::MotionNetNormalization* n) {
    w->prediction.back().stacked_weight.setZero();
    w->prediction.back().biases.setZero();
    n->y_mean = Eigen::Map<const nn::Vector>(y.data(), FeatureLayout::kMotionSize);
  });
}

double RootSpeed(const float* y) { return 30 * std::hypot(y[kRootX], y[kRootX + 1]); }

Eigen::Vector3d Joint(const float* features, int j) {
  const float* p = features + FeatureLayout::kPose.At(j, FeatureLayout::kPosePosition);
  return Eigen::Vector3d(p[0], p[1], p[2]);
}

double BoneLength(const float* features, int j) {
  return (Joint(features, j) - Joint(features, skeleton::Parent(skeleton::JointAt(j)))).norm();
}

int DominantAction(const float* x) {
  const float* a = x + FeatureLayout::kTrajectory.At(FeatureLayout::kCurrentSample,
                                                     FeatureLayout::kTrajectoryActions);
  return static_cast<int>(std::max_element(a, a + 5) - a);
}

// Short rollouts from every test frame.
MotionEvalConfig EveryStart() {
  MotionEvalConfig config;
  config.starts = 10000;
  config.rollouts = 3;
  config.rollout_seconds = 1;
  config.apd_seconds = 0.5;
  return config;
}

void ExpectFinite(const MotionEvalReport& r) {
  for (double v : {r.recon, r.joint_cm, r.root_cm, r.max_bone_drift_cm, r.max_root_speed,
                   r.data_max_root_speed, r.out_of_range_share}) {
    EXPECT_TRUE(std::isfinite(v)) << v;
  }
  EXPECT_TRUE(r.all_finite);
  for (int a = 0; a < 5; ++a) {
    if (r.apd_starts[a] > 0) {
      EXPECT_TRUE(std::isfinite(r.apd[a])) << a;
    } else {
      EXPECT_TRUE(std::isnan(r.apd[a])) << a;
    }
  }
}

void ExpectSame(const MotionEvalReport& a, const MotionEvalReport& b) {
  EXPECT_EQ(a.test_frames, b.test_frames);
  EXPECT_EQ(a.recon, b.recon);
  EXPECT_EQ(a.joint_cm, b.joint_cm);
  EXPECT_EQ(a.root_cm, b.root_cm);
  EXPECT_EQ(a.max_bone_drift_cm, b.max_bone_drift_cm);
  EXPECT_EQ(a.max_root_speed, b.max_root_speed);
  EXPECT_EQ(a.out_of_range_share, b.out_of_range_share);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(a.apd_starts[k], b.apd_starts[k]);
    if (a.apd_starts[k] > 0) {
      EXPECT_EQ(a.apd[k], b.apd[k]) << k;
    }
  }
}

TEST(MotionEvalTest, ConstantOutputGivesTheExactFigures) {
  const auto reader = Open(Dataset());
  const Frames frames = ReadAll(*reader);
  ASSERT_EQ(frames.test.size(), 60u);
  const std::array<float, 647> constant = frames.train[17].y;
  const auto net = ConstantNet(constant);
  const absl::StatusOr<MotionEvalReport> report = EvaluateMotionNet(*net, *reader, EveryStart());
  ASSERT_TRUE(report.ok()) << report.status();
  ExpectFinite(*report);

  // The figures computed here straight from the file.
  const std::vector<float>& stddev = reader->stats().y.stddev;
  double recon = 0, joint_cm = 0, root_cm = 0, drift_cm = 0;
  std::array<int, 5> starts = {};
  for (const model::MotionFrame& frame : frames.test) {
    for (int i = 0; i < 647; ++i) {
      const double e = (static_cast<double>(constant[i]) - frame.y[i]) / stddev[i];
      recon += e * e;
    }
    for (int j = 0; j < 22; ++j) {
      joint_cm += 100 * (Joint(constant.data(), j) - Joint(frame.y.data(), j)).norm() / 22;
      if (j > 0) {
        drift_cm = std::max(drift_cm, 100 * std::abs(BoneLength(constant.data(), j) -
                                                     BoneLength(frame.x.data(), j)));
      }
    }
    root_cm += 100 * std::hypot(constant[kRootX] - frame.y[kRootX],
                                constant[kRootX + 1] - frame.y[kRootX + 1]);
    ++starts[DominantAction(frame.x.data())];
  }
  double data_speed = 0;
  for (const model::MotionFrame& frame : frames.train) {
    data_speed = std::max(data_speed, RootSpeed(frame.y.data()));
  }
  EXPECT_EQ(report->test_frames, 60u);
  EXPECT_NEAR(report->recon, recon / 60, 1e-6 * recon);
  EXPECT_NEAR(report->joint_cm, joint_cm / 60, 1e-4);
  EXPECT_NEAR(report->root_cm, root_cm / 60, 1e-4);
  EXPECT_GT(report->joint_cm, 1);
  EXPECT_EQ(report->starts, 60);
  EXPECT_EQ(report->rollouts, 3);
  EXPECT_NEAR(report->max_bone_drift_cm, drift_cm, 1e-4);
  EXPECT_NEAR(report->max_root_speed, RootSpeed(constant.data()), 1e-5);
  EXPECT_NEAR(report->data_max_root_speed, data_speed, 1e-5);
  EXPECT_GT(report->data_max_root_speed, 0.5);
  // A training frame's Y lies in the training range.
  EXPECT_EQ(report->out_of_range_share, 0);
  EXPECT_EQ(report->apd_starts, starts);
  for (int a = 0; a < 5; ++a) {
    if (starts[a] > 0) {
      EXPECT_EQ(report->apd[a], 0) << a;
    }
  }
  EXPECT_GT(starts[1], 0);  // walk

  // A pose feature far outside the data in every frame.
  std::array<float, 647> outside = constant;
  outside[FeatureLayout::kPose.At(3, FeatureLayout::kPoseVelocity)] = 100;
  const auto far = EvaluateMotionNet(*ConstantNet(outside), *reader, EveryStart());
  ASSERT_TRUE(far.ok()) << far.status();
  EXPECT_EQ(far->out_of_range_share, 1);
  // Beyond the range, but by less than one deviation.
  std::array<float, 647> near = constant;
  const int feature = FeatureLayout::kPose.At(5, FeatureLayout::kPosePosition + 1);
  float high = -INFINITY;
  for (const model::MotionFrame& frame : frames.train) high = std::max(high, frame.y[feature]);
  near[feature] = high + 0.5f * stddev[feature];
  const auto within = EvaluateMotionNet(*ConstantNet(near), *reader, EveryStart());
  ASSERT_TRUE(within.ok()) << within.status();
  EXPECT_EQ(within->out_of_range_share, 0);
}

TEST(MotionEvalTest, ExactOutputReconstructsWithoutError) {
  const auto reader = Open(Dataset());
  // max_test_frames = 1 picks the first test frame.
  const std::array<float, 647> first = ReadAll(*reader).test.front().y;
  MotionEvalConfig config = EveryStart();
  config.max_test_frames = 1;
  const auto report = EvaluateMotionNet(*ConstantNet(first), *reader, config);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_EQ(report->test_frames, 1u);
  EXPECT_EQ(report->recon, 0);
  EXPECT_EQ(report->joint_cm, 0);
  EXPECT_EQ(report->root_cm, 0);
  // Evenly spaced picks.
  config.max_test_frames = 7;
  const auto some = EvaluateMotionNet(*ConstantNet(first), *reader, config);
  ASSERT_TRUE(some.ok());
  EXPECT_EQ(some->test_frames, 7u);
  EXPECT_GT(some->recon, 0);
}

TEST(MotionEvalTest, DiversityComesOnlyFromTheLatent) {
  const auto reader = Open(Dataset());
  const auto net = RandomNet(*reader, 5, 0.1f);
  MotionEvalConfig config = EveryStart();
  config.starts = 8;
  config.rollouts = 4;
  config.sigma = 0;
  const auto degenerate = EvaluateMotionNet(*net, *reader, config);
  ASSERT_TRUE(degenerate.ok()) << degenerate.status();
  ExpectFinite(*degenerate);
  EXPECT_EQ(degenerate->starts, 8);
  int counted = 0;
  for (int a = 0; a < 5; ++a) {
    counted += degenerate->apd_starts[a];
    // Every column of a start sees the same inputs, bit for bit.
    if (degenerate->apd_starts[a] > 0) {
      EXPECT_EQ(degenerate->apd[a], 0) << a;
    }
  }
  EXPECT_EQ(counted, 8);

  config.sigma = 1;
  const auto diverse = EvaluateMotionNet(*net, *reader, config);
  ASSERT_TRUE(diverse.ok()) << diverse.status();
  ExpectFinite(*diverse);
  for (int a = 0; a < 5; ++a) {
    if (diverse->apd_starts[a] > 0) {
      EXPECT_GT(diverse->apd[a], 1e-3) << a;
    }
  }
  // Reconstruction uses z = 0 whatever sigma is.
  EXPECT_EQ(diverse->recon, degenerate->recon);
}

TEST(MotionEvalTest, TheSeedDecidesNotTheThreads) {
  const auto reader = Open(Dataset());
  const auto net = RandomNet(*reader, 5, 0.1f);
  MotionEvalConfig config = EveryStart();
  config.starts = 6;
  config.sigma = 1;
  const auto a = EvaluateMotionNet(*net, *reader, config);
  const auto b = EvaluateMotionNet(*net, *reader, config);
  config.threads = 3;
  const auto threaded = EvaluateMotionNet(*net, *reader, config);
  config.seed = 2;
  const auto c = EvaluateMotionNet(*net, *reader, config);
  ASSERT_TRUE(a.ok() && b.ok() && threaded.ok() && c.ok());
  ExpectSame(*a, *b);
  ExpectSame(*a, *threaded);
  EXPECT_EQ(a->recon, c->recon);
  bool apd_differs = false;
  for (int k = 0; k < 5; ++k) {
    if (a->apd_starts[k] > 0 && a->apd[k] != c->apd[k]) apd_differs = true;
  }
  EXPECT_TRUE(apd_differs);
}

TEST(MotionEvalTest, RolloutsLongerThanTheClipHoldTheGoal) {
  const auto reader = Open(Dataset());
  // 20 s from starts near the clips' ends (the test clips last 0.7-1.3 s).
  MotionEvalConfig config;
  config.starts = 5;
  config.rollouts = 2;
  config.rollout_seconds = 20;
  config.apd_seconds = 20;
  const auto report = EvaluateMotionNet(*RandomNet(*reader, 9, 0.1f), *reader, config);
  ASSERT_TRUE(report.ok()) << report.status();
  ExpectFinite(*report);
  EXPECT_EQ(report->rollout_seconds, 20);
  EXPECT_GE(report->out_of_range_share, 0);
  EXPECT_LE(report->out_of_range_share, 1);
  EXPECT_GT(report->max_root_speed, 0);
}

TEST(MotionEvalTest, AnOverflowingNetworkIsReportedNotAveraged) {
  const auto reader = Open(Dataset());
  // Y = Y_n * 1e38 overflows float wherever |Y_n| > 3.4.
  const auto net = Edited(*RandomNet(*reader, 5),
                          [](model::MotionNetWeights* w, model::MotionNetNormalization* n) {
                            w->prediction.back().biases.setConstant(10);
                            n->y_std.setConstant(1e38f);
                          });
  const auto report = EvaluateMotionNet(*net, *reader, EveryStart());
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_FALSE(report->all_finite);
  EXPECT_EQ(report->out_of_range_share, 1);
  EXPECT_EQ(report->max_root_speed, 0);
  for (int a = 0; a < 5; ++a) {
    EXPECT_EQ(report->apd_starts[a], 0);
    EXPECT_TRUE(std::isnan(report->apd[a]));
  }
  EXPECT_THAT(FormatMotionEvalReport(*report), HasSubstr("| every value finite | no |"));
}

TEST(MotionEvalTest, Errors) {
  const auto reader = Open(Dataset());
  const auto net = RandomNet(*reader, 5);
  auto expect_invalid = [&](const MotionEvalConfig& config, const std::string& field) {
    const absl::StatusOr<MotionEvalReport> report = EvaluateMotionNet(*net, *reader, config);
    EXPECT_EQ(report.status().code(), absl::StatusCode::kInvalidArgument) << field;
    EXPECT_THAT(std::string(report.status().message()), HasSubstr("MotionEvalConfig." + field));
  };
  MotionEvalConfig config;
  config.max_test_frames = -1;
  expect_invalid(config, "max_test_frames");
  config = {};
  config.starts = 0;
  expect_invalid(config, "starts");
  config = {};
  config.rollouts = 1;
  expect_invalid(config, "rollouts");
  config = {};
  config.rollout_seconds = 0;
  expect_invalid(config, "rollout_seconds");
  config = {};
  config.apd_seconds = 61;
  expect_invalid(config, "apd_seconds");
  config = {};
  config.sigma = -1;
  expect_invalid(config, "sigma");
  config = {};
  config.threads = 0;
  expect_invalid(config, "threads");

  const auto train_only =
      Open(WriteDataset("train_only.sampds", {{20, true, model::Split::kTrain}}));
  absl::StatusOr<MotionEvalReport> report = EvaluateMotionNet(*net, *train_only, {});
  EXPECT_EQ(report.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(report.status().message()), HasSubstr("no test-split frames"));
  const auto test_only = Open(WriteDataset("test_only.sampds", {{20, true, model::Split::kTest}}));
  report = EvaluateMotionNet(*net, *test_only, {});
  EXPECT_EQ(report.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(report.status().message()), HasSubstr("no training-split frames"));

  model::MotionNetArchitecture other = SmallArchitecture();
  other.state_size = 10;
  const auto foreign = model::MotionNet::Random(other, 1);
  ASSERT_TRUE(foreign.ok());
  report = EvaluateMotionNet(**foreign, *reader, {});
  EXPECT_EQ(report.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(report.status().message()), HasSubstr("not the layout's"));
}

TEST(MotionEvalTest, TableHasThePapersFigures) {
  MotionEvalReport report;
  report.test_frames = 5000;
  report.starts = 20;
  report.rollouts = 10;
  report.rollout_seconds = 60;
  report.apd_seconds = 10;
  report.sigma = 0.1f;
  report.recon = 12.3456;
  report.max_root_speed = 2.5;
  report.data_max_root_speed = 3.25;
  report.out_of_range_share = 0.125;
  report.apd = {NAN, 4.5, NAN, 3.25, NAN};
  report.apd_starts = {0, 12, 0, 8, 0};
  const std::string table = FormatMotionEvalReport(report);
  EXPECT_THAT(table, HasSubstr("5000 test frames"));
  EXPECT_THAT(table, HasSubstr("20 starts x 10 rollouts of 60.0 s (sigma 0.10)"));
  EXPECT_THAT(table, HasSubstr("| 12.3456 |"));
  EXPECT_THAT(table, HasSubstr("| largest root speed | 2.50 m/s | 3.25 m/s (training Y) |"));
  EXPECT_THAT(table, HasSubstr("| 12.50% |"));
  EXPECT_THAT(table, HasSubstr("| walk | 4.50 | 12 | 5.63 (GT 5.95) |"));
  EXPECT_THAT(table, HasSubstr("| sit | 3.25 | 8 | 5.05 (GT 5.18) |"));
  EXPECT_THAT(table, HasSubstr("| lie down | - | 0 | 6.69 (GT 7.52) |"));
  EXPECT_THAT(table, ::testing::Not(HasSubstr("nan")));
}

using ::samp::testing::CommandRun;

TEST(EvaluateMotionNetCommandTest, UsageErrorsExitTwoNamingTheFlag) {
  testing::ExpectUsageError("evaluate-motionnet --data=a", "--model");
  testing::ExpectUsageError("evaluate-motionnet --model=a", "--data");
  testing::ExpectUsageError("evaluate-motionnet --model=a --data=b --rollouts=1", "rollouts");
  testing::ExpectUsageError("evaluate-motionnet --model=a --data=b --seconds=x", "--seconds=x");
  testing::ExpectUsageError("evaluate-motionnet --model=a --data=b --sigma", "--sigma");
  testing::ExpectUsageError("evaluate-motionnet --model=a --data=b --samples=3", "--samples=3");
}

TEST(EvaluateMotionNetCommandTest, PrintsTheLibrarysReport) {
  const auto reader = Open(Dataset());
  const std::string model_path = TempPath("random.safetensors");
  ASSERT_TRUE(RandomNet(*reader, 4, 0.1f)->Save(model_path).ok());
  const std::string flags = " --data=" + Dataset() + " --starts=4 --rollouts=3 --seconds=2";
  const CommandRun run = testing::RunTrain("evaluate-motionnet --model=" + model_path + flags);
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("rollouts: done"));
  auto net = model::MotionNet::Load(model_path);
  ASSERT_TRUE(net.ok()) << net.status();
  MotionEvalConfig config;
  config.starts = 4;
  config.rollouts = 3;
  config.rollout_seconds = 2;
  config.apd_seconds = 2;  // the command's window is the rollout when shorter than 10 s
  const auto report = EvaluateMotionNet(**net, *reader, config);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_THAT(run.output, HasSubstr(FormatMotionEvalReport(*report)));

  // A missing model or dataset is a run error naming it.
  const CommandRun no_model =
      testing::RunTrain("evaluate-motionnet --model=" + TempPath("none.safetensors") + flags);
  EXPECT_EQ(no_model.exit_status, 1);
  EXPECT_THAT(no_model.output, HasSubstr("none.safetensors"));
  const CommandRun no_data = testing::RunTrain("evaluate-motionnet --model=" + model_path +
                                               " --data=" + TempPath("none.sampds"));
  EXPECT_EQ(no_data.exit_status, 1);
  EXPECT_THAT(no_data.output, HasSubstr("none.sampds"));
}

}  // namespace
}  // namespace samp::training
