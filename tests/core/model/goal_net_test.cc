#include "core/model/goal_net.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "absl/strings/str_format.h"
#include "core/base/seeded_random.h"
#include "core/nn/safetensors.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::model {
namespace {

using nn::Matrix;
using nn::Vector;
using ::samp::base::SeededRandom;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }
std::string Message(const absl::Status& s) { return std::string(s.message()); }

std::unique_ptr<const GoalNet> MakeRandom(const GoalNetArchitecture& a, uint64_t seed) {
  auto net = GoalNet::Random(a, seed);
  EXPECT_TRUE(net.ok()) << net.status();
  return std::move(net).value();
}

Vector RandomGrid(int size, uint64_t seed) {
  SeededRandom random(seed);
  Vector grid(size);
  for (int j = 0; j < size; ++j) grid[j] = random.Uniform(-1.5f, 1.5f);
  return grid;
}

float RelativeError(const Matrix& got, const Matrix& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-30f);
}

// method.md's GoalNet decoder written out directly, one goal at a time.
Vector ReferenceGoal(const GoalNet& net, const Vector& grid, const Vector& z) {
  const GoalNetWeights& w = net.weights();
  const GoalNetNormalization& n = net.normalization();
  Vector h = (grid - n.i_mean).cwiseQuotient(n.i_std);
  for (size_t l = 0; l < w.condition_encoder.size(); ++l) {
    h = w.condition_encoder[l].weight * h + w.condition_encoder[l].bias;
    if (l + 1 < w.condition_encoder.size()) h = h.cwiseMax(0.0f);
  }
  Vector d(z.size() + h.size());
  d << z, h;
  for (size_t l = 0; l < w.decoder.size(); ++l) {
    d = w.decoder[l].weight * d + w.decoder[l].bias;
    if (l + 1 < w.decoder.size()) d = d.cwiseMax(0.0f);
  }
  return d.cwiseProduct(n.goal_std) + n.goal_mean;
}

TEST(GoalNetArchitectureTest, DefaultIsMethodMdsSize) {
  const GoalNetArchitecture a;
  EXPECT_TRUE(a.Validate().ok());
  EXPECT_EQ(a.interaction_size, 2048);
  EXPECT_EQ(a.DecoderInputs(), 67);
  EXPECT_EQ(a.goal_size, 6);
  // 2049*512 + 513*512 + 513*64 + 68*32 + 33*16 + 17*8 + 9*6
  EXPECT_EQ(a.ParameterCount(), 1'049'088 + 262'656 + 32'832 + 2'176 + 528 + 136 + 54);
}

TEST(GoalNetArchitectureTest, RejectsOutOfRangeFieldsByName) {
  GoalNetArchitecture a;
  a.latent_size = 0;
  EXPECT_THAT(Message(a.Validate()), HasSubstr("goalnet architecture: latent_size is 0"));
  a = GoalNetArchitecture();
  a.condition_encoder.clear();
  EXPECT_THAT(Message(a.Validate()), HasSubstr("condition_encoder has 0 layers"));
  a = GoalNetArchitecture();
  a.decoder_hidden[2] = -8;
  EXPECT_THAT(Message(a.Validate()), HasSubstr("decoder_hidden[2] is -8"));
  a = GoalNetArchitecture();
  a.goal_size = 0;
  EXPECT_EQ(a.Validate().code(), absl::StatusCode::kInvalidArgument);
}

TEST(GoalNetTest, SamplesTheRequestedNumberOfGoals) {
  const auto net = MakeRandom(GoalNetArchitecture(), 1);
  const Vector grid = RandomGrid(2048, 2);
  SeededRandom random(3);
  GoalNetScratch scratch;
  Matrix goals;
  ASSERT_TRUE(net->SampleGoals(grid, 100, &random, &scratch, &goals).ok());
  EXPECT_EQ(goals.rows(), 6);
  EXPECT_EQ(goals.cols(), 100);
  EXPECT_TRUE(goals.allFinite());
  // Different z, different goals.
  EXPECT_GT((goals.col(0) - goals.col(1)).norm(), 0.0f);
  ASSERT_TRUE(net->SampleGoals(grid, 0, &random, &scratch, &goals).ok());
  EXPECT_EQ(goals.rows(), 6);
  EXPECT_EQ(goals.cols(), 0);
}

TEST(GoalNetTest, TheSameSeedGivesTheSameGoals) {
  const auto net = MakeRandom(GoalNetArchitecture(), 4);
  const Vector grid = RandomGrid(2048, 5);
  GoalNetScratch scratch;
  Matrix first, second, other;
  SeededRandom a(9), b(9), c(10);
  ASSERT_TRUE(net->SampleGoals(grid, 10, &a, &scratch, &first).ok());
  ASSERT_TRUE(net->SampleGoals(grid, 10, &b, &scratch, &second).ok());
  ASSERT_TRUE(net->SampleGoals(grid, 10, &c, &scratch, &other).ok());
  EXPECT_TRUE((first.array() == second.array()).all());
  EXPECT_FALSE((first.array() == other.array()).all());
}

TEST(GoalNetTest, BatchedDecoderEqualsTheNetworkWrittenOutPerGoal) {
  const auto net = MakeRandom(GoalNetArchitecture(), 6);
  const Vector grid = RandomGrid(2048, 7);
  SeededRandom random(8);
  Matrix z(3, 25);
  for (int g = 0; g < 25; ++g) DrawLatent(1.0f, &random, z.col(g));
  GoalNetScratch scratch;
  Matrix goals;
  ASSERT_TRUE(net->Decode(grid, z, &scratch, &goals).ok());
  Matrix want(6, 25);
  for (int g = 0; g < 25; ++g) want.col(g) = ReferenceGoal(*net, grid, z.col(g));
  EXPECT_LT(RelativeError(goals, want), 1e-5f);
}

TEST(GoalNetTest, SampleGoalsDrawsZColumnByColumnWithSigma) {
  const auto net = MakeRandom(GoalNetArchitecture(), 11);
  const Vector grid = RandomGrid(2048, 12);
  GoalNetScratch scratch;
  Matrix sampled, decoded;
  SeededRandom a(13), b(13);
  ASSERT_TRUE(net->SampleGoals(grid, 4, &a, &scratch, &sampled, 0.5f).ok());
  Matrix z(3, 4);
  for (int g = 0; g < 4; ++g) DrawLatent(0.5f, &b, z.col(g));
  ASSERT_TRUE(net->Decode(grid, z, &scratch, &decoded).ok());
  EXPECT_TRUE((sampled.array() == decoded.array()).all());
  // sigma 0: every goal is the decoder at z = 0.
  ASSERT_TRUE(net->SampleGoals(grid, 3, &a, &scratch, &sampled, 0.0f).ok());
  EXPECT_TRUE((sampled.col(0).array() == sampled.col(2).array()).all());
}

TEST(GoalNetTest, ReportsBadArguments) {
  const auto net = MakeRandom(GoalNetArchitecture(), 14);
  GoalNetScratch scratch;
  Matrix goals;
  SeededRandom random(1);
  const Vector grid = RandomGrid(2048, 1);
  EXPECT_THAT(Message(net->SampleGoals(RandomGrid(2047, 1), 1, &random, &scratch, &goals)),
              HasSubstr("grid has 2047 values, expected 2048"));
  EXPECT_THAT(Message(net->SampleGoals(grid, -1, &random, &scratch, &goals)),
              HasSubstr("count is -1"));
  EXPECT_THAT(Message(net->SampleGoals(grid, 5000, &random, &scratch, &goals)),
              HasSubstr("count is 5000"));
  EXPECT_THAT(Message(net->SampleGoals(grid, 2, &random, &scratch, &goals, -1.0f)),
              HasSubstr("sigma is -1"));
  EXPECT_THAT(Message(net->Decode(grid, Matrix::Zero(4, 2), &scratch, &goals)),
              HasSubstr("z has 4 rows, expected 3"));
}

class GoalNetFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    GoalNetArchitecture a;
    a.condition_encoder = {32, 16};  // small and quick; sizes are the layout's
    net_ = MakeRandom(a, 21);
    auto file = net_->ToTensorFile();
    ASSERT_TRUE(file.ok()) << file.status();
    file_ = *std::move(file);
  }
  absl::Status FromFile() const { return GoalNet::FromTensorFile(file_).status(); }

  std::unique_ptr<const GoalNet> net_;
  nn::TensorFile file_;
};

TEST_F(GoalNetFileTest, SaveAndLoadGiveBitIdenticalGoals) {
  const std::string path = TempPath("goalnet_round_trip.safetensors");
  ASSERT_TRUE(net_->Save(path).ok());
  auto loaded = GoalNet::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const Vector grid = RandomGrid(2048, 3);
  GoalNetScratch scratch;
  Matrix before, after;
  SeededRandom a(4), b(4);
  ASSERT_TRUE(net_->SampleGoals(grid, 8, &a, &scratch, &before).ok());
  ASSERT_TRUE((*loaded)->SampleGoals(grid, 8, &b, &scratch, &after).ok());
  EXPECT_TRUE((before.array() == after.array()).all());
  EXPECT_EQ(file_.metadata.at("format"), "samp.goalnet");
  EXPECT_EQ(file_.metadata.at("condition_encoder_sizes"), "32,16");
  EXPECT_EQ(file_.metadata.at("decoder_hidden_sizes"), "32,16,8");
  EXPECT_EQ(file_.tensors.at("decoder.0.weight").shape, (std::vector<int64_t>{32, 3 + 16}));
  EXPECT_EQ(file_.tensors.at("decoder.3.weight").shape, (std::vector<int64_t>{6, 8}));
}

TEST_F(GoalNetFileTest, RefusesWrongShapeMissingTensorAndOtherLayout) {
  nn::Tensor& t = file_.tensors.at("condition_encoder.1.weight");
  t.shape = {16, 31};
  t.values.resize(16 * 31);
  EXPECT_THAT(Message(FromFile()),
              HasSubstr("tensor \"condition_encoder.1.weight\" has shape [16, 31], expected "
                        "[16, 32]"));
  SetUp();
  file_.tensors.erase("normalization.goal_mean");
  EXPECT_THAT(Message(FromFile()), HasSubstr("tensor \"normalization.goal_mean\" is missing"));
  SetUp();
  file_.metadata["layout_hash"] = "00000000000000ff";
  EXPECT_EQ(FromFile().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(Message(FromFile()), AllOf(HasSubstr("00000000000000ff"),
                                         HasSubstr(absl::StrFormat("%016x", LayoutHash()))));
  SetUp();
  file_.metadata["goal_size"] = "7";
  EXPECT_EQ(FromFile().code(), absl::StatusCode::kFailedPrecondition);
  SetUp();
  file_.metadata["format"] = "samp.motionnet";  // a MotionNet file is not a GoalNet file
  EXPECT_THAT(Message(FromFile()), HasSubstr("metadata \"format\""));
}

TEST_F(GoalNetFileTest, RefusesATruncatedFile) {
  const std::string path = TempPath("goalnet_truncated.safetensors");
  ASSERT_TRUE(net_->Save(path).ok());
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() - 1);
  EXPECT_EQ(GoalNet::Load(path).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace samp::model
