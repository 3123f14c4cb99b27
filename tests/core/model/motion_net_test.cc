#include "core/model/motion_net.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/seeded_random.h"
#include "core/model/kernel_isa.h"
#include "core/model/latent.h"
#include "core/model/task_runner.h"
#include "core/nn/safetensors.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/model/odd_architecture.h"

namespace samp::model {
namespace {

using nn::Matrix;
using ::samp::base::SeededRandom;
using ::testing::AllOf;
using ::testing::HasSubstr;
using L = FeatureLayout;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }
std::string Message(const absl::Status& s) { return std::string(s.message()); }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

using testing::OddArchitecture;

// The feature layout's X and I with small hidden layers: what a weight file
// can hold, at a test's speed.
MotionNetArchitecture LayoutSizedArchitecture() {
  MotionNetArchitecture a;
  a.latent_size = 8;
  a.experts = 3;
  a.interaction_encoder = {16, 12};
  a.gating_hidden = {16};
  a.expert_hidden = {24};
  return a;
}

struct Inputs {
  Matrix x, i, z;
};
// Raw inputs around the network's statistics (Random draws means in
// [-1, 1] and deviations in [0.5, 2]) and z with sigma 0.1, each
// character's column from its own seed.
Inputs RandomInputs(const MotionNetArchitecture& a, int batch, uint64_t seed) {
  Inputs in;
  in.x.resize(a.state_size, batch);
  in.i.resize(a.interaction_size, batch);
  in.z.resize(a.latent_size, batch);
  for (int b = 0; b < batch; ++b) {
    SeededRandom random(seed + b);
    for (int r = 0; r < a.state_size; ++r) in.x(r, b) = random.Uniform(-2.0f, 2.0f);
    for (int r = 0; r < a.interaction_size; ++r) in.i(r, b) = random.Uniform(-2.0f, 2.0f);
    DrawLatent(kMotionNetLatentSigma, &random, in.z.col(b));
  }
  return in;
}

float RelativeError(const Matrix& got, const Matrix& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-30f);
}

// The largest RelativeError a kernel variant may show against the fp32
// reference paths (EvaluateBlended, EvaluateReference) or another variant.
// The fp32 variants differ by summation order only. bf16 rounds every
// weight and every layer's input to 8 significant bits; through the
// encoder, gating and prediction layers that measured, on these tests'
// nets and seeds, 7.6e-4 (OddArchitecture), 1.12e-3
// (LayoutSizedArchitecture) and 6.9e-4 at full size, and 5e-4 to 1.2e-3
// over six other seeds with 16 characters each: the bound sits a little
// above the largest.
float ReferenceTolerance(KernelIsa isa) { return isa == KernelIsa::kV4Bf16 ? 1.5e-3f : 1e-5f; }

std::unique_ptr<const MotionNet> MakeRandom(const MotionNetArchitecture& a, uint64_t seed) {
  auto net = MotionNet::Random(a, seed);
  EXPECT_TRUE(net.ok()) << net.status();
  return std::move(net).value();
}

std::unique_ptr<const MotionNet> OnKernel(const MotionNet& net, KernelIsa isa) {
  auto other = net.WithKernel(isa);
  EXPECT_TRUE(other.ok()) << other.status();
  return std::move(other).value();
}

std::unique_ptr<const MotionNet> MakeRandom(const MotionNetArchitecture& a, uint64_t seed,
                                            KernelIsa isa) {
  return OnKernel(*MakeRandom(a, seed), isa);
}

Matrix Evaluate(const MotionNet& net, const Inputs& in, TaskRunner* runner = nullptr) {
  MotionNetScratch scratch;
  Matrix y;
  const absl::Status status = net.Evaluate(in.x, in.i, in.z, &scratch, &y, runner);
  EXPECT_TRUE(status.ok()) << status;
  return y;
}

// ---------------------------------------------------------------------------
// Architecture

TEST(MotionNetArchitectureTest, DefaultIsTheAuthorsFullSize) {
  const MotionNetArchitecture a;
  EXPECT_TRUE(a.Validate().ok());
  EXPECT_EQ(a.state_size, 647);
  EXPECT_EQ(a.interaction_size, 2048);
  EXPECT_EQ(a.GatingInputs(), 711);
  EXPECT_EQ(a.ExpertInputs(0), 967);
  EXPECT_EQ(a.ExpertInputs(1), 576);
  EXPECT_EQ(a.ExpertInputs(2), 576);
  // method.md: about 15.1 M parameters and 30 MFLOP per frame. Encoder
  // 656,128 + gating 498,956 + 12 experts x 1,164,359.
  EXPECT_EQ(a.ParameterCount(), 15'127'392);
  EXPECT_EQ(a.FlopsPerFrame(), 30'211'584);
}

TEST(MotionNetArchitectureTest, RejectsEachOutOfRangeFieldByName) {
  const auto error_of = [](void (*edit)(MotionNetArchitecture*)) {
    MotionNetArchitecture a;
    edit(&a);
    return a.Validate();
  };
  struct Case {
    void (*edit)(MotionNetArchitecture*);
    const char* text;
  };
  const Case cases[] = {
      {[](MotionNetArchitecture* a) { a->state_size = 0; }, "state_size is 0"},
      {[](MotionNetArchitecture* a) { a->interaction_size = 70000; }, "interaction_size is 70000"},
      {[](MotionNetArchitecture* a) { a->latent_size = -1; }, "latent_size is -1"},
      {[](MotionNetArchitecture* a) { a->experts = 0; }, "experts is 0"},
      {[](MotionNetArchitecture* a) { a->experts = 257; }, "experts is 257"},
      {[](MotionNetArchitecture* a) { a->interaction_encoder.clear(); },
       "interaction_encoder has 0 layers"},
      {[](MotionNetArchitecture* a) { a->gating_hidden.assign(17, 8); },
       "gating_hidden has 17 layers"},
      {[](MotionNetArchitecture* a) { a->expert_hidden[1] = 0; }, "expert_hidden[1] is 0"},
      {[](MotionNetArchitecture* a) { a->interaction_encoder[0] = 20000; },
       "interaction_encoder[0] is 20000"},
      // 64 experts x 16 layers of 16384 x 16384: far beyond 2^28 parameters.
      {[](MotionNetArchitecture* a) {
         a->experts = 64;
         a->expert_hidden.assign(4, 16384);
       },
       "parameters, more than the limit"},
  };
  for (const Case& c : cases) {
    const absl::Status status = error_of(c.edit);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.text;
    EXPECT_THAT(Message(status), AllOf(HasSubstr("motionnet architecture"), HasSubstr(c.text)));
  }
}

TEST(MotionNetArchitectureTest, CreateRejectsLayersThatDoNotMatch) {
  auto net = MotionNet::Random(OddArchitecture(), 1);
  ASSERT_TRUE(net.ok()) << net.status();
  MotionNetWeights weights = (*net)->weights();
  weights.prediction[1].biases.resize(29, 3);  // 3 experts' biases, the architecture has 4
  auto bad = MotionNet::Create(OddArchitecture(), weights, (*net)->normalization());
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(bad.status()), HasSubstr("prediction.1.bias is 29 x 3, expected 29 x 4"));

  weights = (*net)->weights();
  weights.gating.pop_back();
  bad = MotionNet::Create(OddArchitecture(), weights, (*net)->normalization());
  EXPECT_THAT(Message(bad.status()), HasSubstr("gating has 1 layers, the architecture 2"));

  MotionNetNormalization n = (*net)->normalization();
  n.i_std[3] = -1.0f;
  bad = MotionNet::Create(OddArchitecture(), (*net)->weights(), n);
  EXPECT_THAT(Message(bad.status()), HasSubstr("normalization.i_std[3] is -1"));
  n = (*net)->normalization();
  n.y_mean[0] = std::numeric_limits<float>::quiet_NaN();
  bad = MotionNet::Create(OddArchitecture(), (*net)->weights(), n);
  EXPECT_THAT(Message(bad.status()), HasSubstr("normalization.y_mean[0]"));
}

// ---------------------------------------------------------------------------
// Evaluation

// Every test below runs once per kernel variant; a variant this CPU cannot
// run is skipped (and says so).
class MotionNetKernelTest : public ::testing::TestWithParam<KernelIsa> {
 protected:
  void SetUp() override {
    if (!KernelIsaSupported(GetParam())) {
      GTEST_SKIP() << "this CPU does not run kernel " << KernelIsaName(GetParam());
    }
  }
  KernelIsa isa() const { return GetParam(); }
};

TEST_P(MotionNetKernelTest, StackedEngineEqualsPerCharacterBlending) {
  for (const MotionNetArchitecture& a : {OddArchitecture(), LayoutSizedArchitecture()}) {
    SCOPED_TRACE(absl::StrCat("state_size ", a.state_size));
    const auto net = MakeRandom(a, 5, isa());
    const Inputs in = RandomInputs(a, 19, 100);
    const Matrix y = Evaluate(*net, in);
    MotionNetScratch scratch;
    Matrix blended;
    ASSERT_TRUE(net->EvaluateBlended(in.x, in.i, in.z, &scratch, &blended).ok());
    EXPECT_LT(RelativeError(y, blended), ReferenceTolerance(isa()));
    Matrix stacked;
    ASSERT_TRUE(
        net->EvaluateReference(MotionNet::Reference::kStacked, in.x, in.i, in.z, &scratch, &stacked)
            .ok());
    EXPECT_LT(RelativeError(y, stacked), ReferenceTolerance(isa()));
    // The latent code matters: the same X and I with another z differ.
    Inputs other = in;
    other.z *= 10.0f;
    EXPECT_GT(RelativeError(Evaluate(*net, other), y), 1e-4f);
  }
}

TEST_P(MotionNetKernelTest, FullSizeStackedEngineEqualsPerCharacterBlending) {
  const MotionNetArchitecture a;
  const auto net = MakeRandom(a, 6);
  const Inputs in = RandomInputs(a, 3, 200);
  MotionNetScratch scratch;
  Matrix blended;
  ASSERT_TRUE(net->EvaluateBlended(in.x, in.i, in.z, &scratch, &blended).ok());
  const Matrix y = Evaluate(*OnKernel(*net, isa()), in);
  const float error = RelativeError(y, blended);
  EXPECT_LT(error, ReferenceTolerance(isa()));
  // Reduced precision shows: WithKernel really repacked for bf16.
  if (isa() == KernelIsa::kV4Bf16) {
    EXPECT_GT(error, 1e-5f);
  }
  EXPECT_TRUE(y.allFinite());
}

TEST(MotionNetTest, CreatePacksForTheDefaultKernelAndWithKernelForAnother) {
  const MotionNetArchitecture a = OddArchitecture();
  const auto net = MakeRandom(a, 7);
  EXPECT_EQ(net->kernel(), DefaultKernelIsa());
  const Inputs in = RandomInputs(a, 5, 11);
  const Matrix y = Evaluate(*net, in);
  for (KernelIsa isa : SupportedKernelIsas()) {
    const auto other = OnKernel(*net, isa);
    EXPECT_EQ(other->kernel(), isa);
    // The same weights: the frames differ by rounding at most (bf16's when
    // either side is bf16, as under SAMP_KERNEL=bf16), and not at all on the
    // default's own kernel.
    const Matrix y_other = Evaluate(*other, in);
    EXPECT_LT(RelativeError(y_other, y),
              std::max(ReferenceTolerance(isa), ReferenceTolerance(net->kernel())))
        << KernelIsaName(isa);
    if (isa == net->kernel()) {
      EXPECT_TRUE((y_other.array() == y.array()).all());
    }
  }
  for (KernelIsa isa : {KernelIsa::kV2, KernelIsa::kV3, KernelIsa::kV4, KernelIsa::kV4Bf16}) {
    if (KernelIsaSupported(isa)) continue;
    const auto refused = net->WithKernel(isa);
    EXPECT_EQ(refused.status().code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_THAT(Message(refused.status()), HasSubstr(KernelIsaName(isa)));
  }
}

// Y depends on X and I only through (X - mean) / std and (I - mean) / std,
// and Y = Y_n * std + mean: the same network with identity statistics,
// fed normalised inputs, gives Y_n.
TEST(MotionNetTest, NormalisesInputsAndDenormalisesOutputs) {
  const MotionNetArchitecture a = OddArchitecture();
  const auto net = MakeRandom(a, 8);
  const MotionNetNormalization& n = net->normalization();
  MotionNetNormalization identity;
  identity.x_mean = identity.y_mean = nn::Vector::Zero(a.state_size);
  identity.x_std = identity.y_std = nn::Vector::Ones(a.state_size);
  identity.i_mean = nn::Vector::Zero(a.interaction_size);
  identity.i_std = nn::Vector::Ones(a.interaction_size);
  auto plain = MotionNet::Create(a, net->weights(), identity);
  ASSERT_TRUE(plain.ok()) << plain.status();

  const Inputs in = RandomInputs(a, 7, 300);
  Inputs normalised = in;
  normalised.x = ((in.x.colwise() - n.x_mean).array().colwise() / n.x_std.array()).matrix();
  normalised.i = ((in.i.colwise() - n.i_mean).array().colwise() / n.i_std.array()).matrix();
  const Matrix y_n = Evaluate(**plain, normalised);
  const Matrix want = ((y_n.array().colwise() * n.y_std.array()).colwise() + n.y_mean.array());
  EXPECT_LT(RelativeError(Evaluate(*net, in), want), 1e-6f);
}

TEST(MotionNetTest, ZeroDeviationsBecomeOne) {
  const MotionNetArchitecture a = OddArchitecture();
  const auto net = MakeRandom(a, 9);
  MotionNetNormalization n = net->normalization();
  n.x_std[2] = 0.0f;
  n.y_std[0] = 0.0f;
  n.i_std[66] = 1e-6f;  // below kMinStddev: constant up to noise
  auto created = MotionNet::Create(a, net->weights(), n);
  ASSERT_TRUE(created.ok()) << created.status();
  EXPECT_EQ((*created)->normalization().x_std[2], 1.0f);
  EXPECT_EQ((*created)->normalization().y_std[0], 1.0f);
  EXPECT_EQ((*created)->normalization().i_std[66], 1.0f);
  EXPECT_EQ((*created)->normalization().x_std[3], n.x_std[3]);
  EXPECT_TRUE(Evaluate(**created, RandomInputs(a, 2, 1)).allFinite());
}

TEST(MotionNetTest, ReportsInputsOfTheWrongShape) {
  const MotionNetArchitecture a = OddArchitecture();
  const auto net = MakeRandom(a, 10);
  const Inputs in = RandomInputs(a, 4, 1);
  MotionNetScratch scratch;
  Matrix y;
  absl::Status status = net->Evaluate(in.x.topRows(40), in.i, in.z, &scratch, &y);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(status), HasSubstr("x_raw has 40 rows, expected 41"));
  status = net->Evaluate(in.x, in.i.bottomRows(60), in.z, &scratch, &y);
  EXPECT_THAT(Message(status), HasSubstr("i_raw has 60 rows, expected 67"));
  status = net->Evaluate(in.x, in.i, in.z.leftCols(3), &scratch, &y);
  EXPECT_THAT(Message(status), HasSubstr("batch sizes differ: x_raw 4, i_raw 4, z 3"));
  status = net->EvaluateBlended(in.x, in.i, in.z.topRows(4), &scratch, &y);
  EXPECT_THAT(Message(status), HasSubstr("z has 4 rows, expected 5"));
  // An empty batch is a valid (if idle) tick.
  ASSERT_TRUE(
      net->Evaluate(in.x.leftCols(0), in.i.leftCols(0), in.z.leftCols(0), &scratch, &y).ok());
  EXPECT_EQ(y.rows(), 41);
  EXPECT_EQ(y.cols(), 0);
}

// The determinism contract: a character evaluated alone and inside a
// batch of 200 gets the same Y bit for bit, with z from its own seed, on one
// thread or two, whatever the other characters are; on every kernel variant
// this CPU runs.
void ExpectBatchInvariance(const MotionNetArchitecture& a, KernelIsa isa) {
  SCOPED_TRACE(absl::StrCat("kernel ", KernelIsaName(isa)));
  const auto net = MakeRandom(a, 12, isa);
  const int batch = 200;
  const Inputs in = RandomInputs(a, batch, 5000);
  ThreadTeam team(2);
  const Matrix together = Evaluate(*net, in);
  const Matrix threaded = Evaluate(*net, in, &team);
  EXPECT_TRUE((threaded.array() == together.array()).all());
  MotionNetScratch scratch;  // one scratch reused across batch sizes
  Matrix alone;
  for (int b = 0; b < batch; ++b) {
    // Alone: its inputs rebuilt from its own seed, as a session would.
    const Inputs own = RandomInputs(a, 1, 5000 + b);
    ASSERT_TRUE(net->Evaluate(own.x, own.i, own.z, &scratch, &alone, b % 2 ? &team : nullptr).ok());
    ASSERT_TRUE((alone.col(0).array() == together.col(b).array()).all())
        << "character " << b << " differs by "
        << (alone.col(0) - together.col(b)).cwiseAbs().maxCoeff();
  }
  // Inside other batches: a window of 13 starting at an odd offset.
  Matrix window;
  ASSERT_TRUE(net->Evaluate(in.x.middleCols(37, 13), in.i.middleCols(37, 13),
                            in.z.middleCols(37, 13), &scratch, &window, &team)
                  .ok());
  EXPECT_TRUE((window.array() == together.middleCols(37, 13).array()).all());
}

TEST_P(MotionNetKernelTest, CharacterAloneEqualsCharacterInsideABatchOf200) {
  ExpectBatchInvariance(OddArchitecture(), isa());
}

TEST_P(MotionNetKernelTest, FullSizeCharacterAloneEqualsCharacterInsideABatchOf200) {
  ExpectBatchInvariance(MotionNetArchitecture(), isa());
}

std::string VariantName(const ::testing::TestParamInfo<KernelIsa>& info) {
  return std::string(KernelIsaName(info.param));
}

INSTANTIATE_TEST_SUITE_P(Variants, MotionNetKernelTest,
                         ::testing::Values(KernelIsa::kV2, KernelIsa::kV3, KernelIsa::kV4,
                                           KernelIsa::kV4Bf16),
                         VariantName);

TEST(MotionNetTest, SteadyStateReusesScratchAndGivesTheSameFrames) {
  const MotionNetArchitecture a = OddArchitecture();
  const auto net = MakeRandom(a, 13);
  const Inputs in = RandomInputs(a, 9, 77);
  MotionNetScratch scratch;
  Matrix first, second;
  ASSERT_TRUE(net->Evaluate(in.x, in.i, in.z, &scratch, &first).ok());
  const float* buffer = first.data();
  ASSERT_TRUE(net->Evaluate(in.x, in.i, in.z, &scratch, &first).ok());
  EXPECT_EQ(first.data(), buffer);  // the output was not reallocated
  ASSERT_TRUE(net->Evaluate(in.x, in.i, in.z, &scratch, &second).ok());
  EXPECT_TRUE((first.array() == second.array()).all());
}

// ---------------------------------------------------------------------------
// Latent codes

TEST(LatentTest, DrawsSigmaTimesTheSourcesNormals) {
  SeededRandom a(42);
  SeededRandom b(42);
  nn::Vector z(6);
  DrawLatent(0.1f, &a, z);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(z[j], 0.1f * b.Normal());
  nn::Vector again(6);
  DrawLatent(0.1f, &a, again);  // the stream moves on
  EXPECT_NE(again[0], z[0]);
}

TEST(LatentTest, BatchColumnsComeFromTheirOwnSources) {
  SeededRandom s0(1), s1(2), t0(1), t1(2);
  SeededRandom* sources[] = {&s0, &s1};
  Matrix z;
  DrawLatentBatch(kMotionNetLatentSigma, 4, sources, &z);
  ASSERT_EQ(z.rows(), 4);
  ASSERT_EQ(z.cols(), 2);
  nn::Vector alone(4);
  DrawLatent(kMotionNetLatentSigma, &t1, alone);
  EXPECT_TRUE((z.col(1).array() == alone.array()).all());
  DrawLatent(kMotionNetLatentSigma, &t0, alone);
  EXPECT_TRUE((z.col(0).array() == alone.array()).all());
}

TEST(LatentTest, DrawsHaveTheRequestedSpread) {
  SeededRandom random(3);
  nn::Vector z(20000);
  DrawLatent(kMotionNetLatentSigma, &random, z);
  const double mean = z.mean();
  const double deviation = std::sqrt((z.array() - mean).square().mean());
  EXPECT_NEAR(mean, 0.0, 0.003);
  EXPECT_NEAR(deviation, 0.1, 0.003);
}

TEST(LatentTest, RejectsInvalidSigma) {
  EXPECT_TRUE(ValidateLatentSigma(0.0f).ok());
  EXPECT_TRUE(ValidateLatentSigma(kGoalNetLatentSigma).ok());
  for (float bad : {-0.1f, 11.0f, std::numeric_limits<float>::quiet_NaN(),
                    std::numeric_limits<float>::infinity()}) {
    const absl::Status status = ValidateLatentSigma(bad, "command.sigma");
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(Message(status), HasSubstr("command.sigma"));
  }
}

// ---------------------------------------------------------------------------
// Weight files

class MotionNetFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    net_ = MakeRandom(LayoutSizedArchitecture(), 21);
    auto file = net_->ToTensorFile();
    ASSERT_TRUE(file.ok()) << file.status();
    file_ = *std::move(file);
  }
  absl::Status FromFile() const { return MotionNet::FromTensorFile(file_).status(); }
  // Writes file_ and returns the bytes.
  std::string WriteFile(const std::string& path) const {
    EXPECT_TRUE(nn::WriteSafetensors(path, file_).ok());
    return ReadAll(path);
  }

  std::unique_ptr<const MotionNet> net_;
  nn::TensorFile file_;
};

TEST_F(MotionNetFileTest, SaveAndLoadGiveBitIdenticalFrames) {
  const std::string path = TempPath("motionnet_round_trip.safetensors");
  ASSERT_TRUE(net_->Save(path).ok());
  auto loaded = MotionNet::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const Inputs in = RandomInputs(LayoutSizedArchitecture(), 6, 9);
  EXPECT_TRUE((Evaluate(**loaded, in).array() == Evaluate(*net_, in).array()).all());
  auto again = (*loaded)->ToTensorFile();
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->metadata, file_.metadata);
  ASSERT_EQ(again->tensors.size(), file_.tensors.size());
  for (const auto& [name, tensor] : file_.tensors) {
    EXPECT_EQ(again->tensors.at(name).shape, tensor.shape) << name;
    EXPECT_EQ(again->tensors.at(name).values, tensor.values) << name;
  }
}

TEST_F(MotionNetFileTest, MetadataDescribesTheArchitectureAndTheLayout) {
  EXPECT_EQ(file_.metadata.at("format"), "samp.motionnet");
  EXPECT_EQ(file_.metadata.at("experts"), "3");
  EXPECT_EQ(file_.metadata.at("latent_size"), "8");
  EXPECT_EQ(file_.metadata.at("interaction_encoder_sizes"), "16,12");
  EXPECT_EQ(file_.metadata.at("gating_hidden_sizes"), "16");
  EXPECT_EQ(file_.metadata.at("expert_hidden_sizes"), "24");
  EXPECT_EQ(file_.metadata.at("expert_activation"), "elu");
  EXPECT_EQ(file_.metadata.at("layout_hash"), absl::StrFormat("%016x", LayoutHash()));
  EXPECT_EQ(file_.metadata.at("layout_identity"), LayoutIdentity());
  EXPECT_EQ(file_.metadata.at("layout_motion_size"), "647");
  EXPECT_EQ(file_.tensors.at("prediction.0.weight").shape,
            (std::vector<int64_t>{3, 24, 8 + 647 + 12}));
  EXPECT_EQ(file_.tensors.at("prediction.1.bias").shape, (std::vector<int64_t>{3, 647}));
  EXPECT_EQ(file_.tensors.at("gating.1.weight").shape, (std::vector<int64_t>{3, 16}));
  EXPECT_EQ(file_.tensors.at("interaction_encoder.0.weight").shape,
            (std::vector<int64_t>{16, 2048}));
  EXPECT_EQ(file_.tensors.at("normalization.i_std").shape, (std::vector<int64_t>{2048}));
  EXPECT_EQ(file_.tensors.size(), 2u * (2 + 2 + 2) + 6);
}

TEST_F(MotionNetFileTest, TensorLayoutIsPyTorchs) {
  // [experts, outputs, inputs] in C order: element (k, o, i).
  const nn::Tensor& w = file_.tensors.at("prediction.0.weight");
  const nn::Mixture& layer = net_->weights().prediction[0];
  const int outputs = 24;
  const int inputs = 667;
  EXPECT_EQ(w.values[(2 * outputs + 5) * inputs + 7], layer.stacked_weight(2 * outputs + 5, 7));
  EXPECT_EQ(file_.tensors.at("prediction.0.bias").values[1 * outputs + 3], layer.biases(3, 1));
  const nn::Tensor& g = file_.tensors.at("gating.0.weight");
  EXPECT_EQ(g.values[4 * (8 + 647) + 9], net_->weights().gating[0].weight(4, 9));
}

TEST_F(MotionNetFileTest, RefusesATensorOfTheWrongShapeByName) {
  nn::Tensor& t = file_.tensors.at("prediction.0.weight");
  t.shape = {3, 24, 666};
  t.values.resize(3 * 24 * 666);
  const absl::Status status = FromFile();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(status), HasSubstr("tensor \"prediction.0.weight\" has shape [3, 24, 666], "
                                         "expected [3, 24, 667]"));
}

TEST_F(MotionNetFileTest, RefusesAMissingTensorByName) {
  file_.tensors.erase("gating.1.bias");
  EXPECT_THAT(Message(FromFile()), HasSubstr("tensor \"gating.1.bias\" is missing"));
  SetUp();
  file_.tensors.erase("normalization.y_std");
  EXPECT_THAT(Message(FromFile()), HasSubstr("tensor \"normalization.y_std\" is missing"));
}

TEST_F(MotionNetFileTest, RefusesATensorThatBelongsToNoLayer) {
  file_.tensors["prediction.2.weight"] = file_.tensors.at("prediction.1.weight");
  EXPECT_THAT(Message(FromFile()),
              HasSubstr("tensor \"prediction.2.weight\" is not part of the motionnet"));
}

TEST_F(MotionNetFileTest, RefusesAFileForAnotherLayoutNamingBothHashes) {
  file_.metadata["layout_hash"] = "0123456789abcdef";
  const absl::Status status = FromFile();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(Message(status), AllOf(HasSubstr("0123456789abcdef"),
                                     HasSubstr(absl::StrFormat("%016x", LayoutHash()))));
  // Through a file on disk, the error also names the path.
  const std::string path = TempPath("motionnet_other_layout.safetensors");
  WriteFile(path);
  auto loaded = MotionNet::Load(path);
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(Message(loaded.status()), HasSubstr(path));
}

TEST_F(MotionNetFileTest, RefusesStateSizesOtherThanTheLayouts) {
  file_.metadata["state_size"] = "646";
  const absl::Status status = FromFile();
  EXPECT_EQ(status.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(Message(status), HasSubstr("state_size 646"));
  // Nor is such a network written.
  auto odd = MakeRandom(OddArchitecture(), 1)->ToTensorFile();
  EXPECT_EQ(odd.status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST_F(MotionNetFileTest, RefusesBadMetadataByKey) {
  const std::pair<const char*, const char*> edits[] = {
      {"experts", "three"},           {"experts", "0"},        {"latent_size", "8 "},
      {"expert_hidden_sizes", "24,"}, {"format", "motionnet"}, {"expert_activation", "tanh"},
      {"gating_output", "sigmoid"},   {"format_version", "2"}};
  for (const auto& [key, value] : edits) {
    SetUp();
    file_.metadata[key] = value;
    const absl::Status status = FromFile();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << key;
    EXPECT_THAT(Message(status), HasSubstr(absl::StrFormat("metadata \"%s\"", key)));
  }
  SetUp();
  file_.metadata.erase("gating_hidden_sizes");
  EXPECT_THAT(Message(FromFile()), HasSubstr("metadata \"gating_hidden_sizes\" is missing"));
  // Metadata that disagrees with the tensors: the tensors' shapes say so.
  SetUp();
  file_.metadata["experts"] = "4";
  EXPECT_THAT(Message(FromFile()),
              HasSubstr("gating.1.weight\" has shape [3, 16], expected [4, 16]"));
}

TEST_F(MotionNetFileTest, RefusesANaNNamingTheTensor) {
  const std::string path = TempPath("motionnet_nan.safetensors");
  std::string bytes = WriteFile(path);
  // Find "gating.0.bias" by its offsets in the header and poison its first value.
  uint64_t header = 0;
  std::memcpy(&header, bytes.data(), 8);
  const nn::Tensor& bias = file_.tensors.at("gating.0.bias");
  const std::string needle(reinterpret_cast<const char*>(bias.values.data()), 4 * 16);
  const size_t at = bytes.find(needle, 8 + header);
  ASSERT_NE(at, std::string::npos);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&bytes[at + 4], &nan, 4);
  WriteAll(path, bytes);
  auto loaded = MotionNet::Load(path);
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(loaded.status()),
              HasSubstr("tensor \"gating.0.bias\": value 1 (flat index, C order) is NaN"));
}

TEST_F(MotionNetFileTest, RefusesATruncatedFile) {
  const std::string path = TempPath("motionnet_truncated.safetensors");
  const std::string bytes = WriteFile(path);
  for (size_t keep : {bytes.size() - 4, bytes.size() / 2, size_t{100}, size_t{5}}) {
    WriteAll(path, bytes.substr(0, keep));
    auto loaded = MotionNet::Load(path);
    EXPECT_EQ(loaded.status().code(), absl::StatusCode::kInvalidArgument) << keep;
    EXPECT_THAT(Message(loaded.status()), HasSubstr(path));
  }
}

TEST_F(MotionNetFileTest, RefusesAnOversizeHeader) {
  const std::string path = TempPath("motionnet_big_header.safetensors");
  std::string bytes = WriteFile(path);
  const uint64_t huge = uint64_t{1} << 40;
  std::memcpy(&bytes[0], &huge, 8);  // little-endian on our targets
  WriteAll(path, bytes);
  auto loaded = MotionNet::Load(path);
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Message(loaded.status()),
              HasSubstr("header length 1099511627776 is above the limit"));
  // The limit is the caller's: a valid file refused under a tiny limit.
  bytes = WriteFile(path);
  nn::TensorFileLimits limits;
  limits.max_header_bytes = 512;
  EXPECT_THAT(Message(MotionNet::Load(path, limits).status()), HasSubstr("above the limit of 512"));
}

TEST(MotionNetFullSizeFileTest, RoundTripsTheAuthorsSize) {
  const auto net = MakeRandom(MotionNetArchitecture(), 31);
  const std::string path = TempPath("motionnet_full.safetensors");
  ASSERT_TRUE(net->Save(path).ok());
  auto loaded = MotionNet::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const Inputs in = RandomInputs(MotionNetArchitecture(), 2, 4);
  EXPECT_TRUE((Evaluate(**loaded, in).array() == Evaluate(*net, in).array()).all());
  std::remove(path.c_str());
}

}  // namespace
}  // namespace samp::model
