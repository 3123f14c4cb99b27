#include "training/goal_trainer.h"

#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/base/progress_bar.h"
#include "core/base/seeded_random.h"
#include "core/base/status_macros.h"
#include "core/model/feature_layout.h"
#include "training/epoch_loop.h"
#include "training/loss_plot.h"
#include "training/torch_support.h"

namespace samp::training {
namespace {

using internal::Activated;
using internal::EpochSeed;
using internal::Linears;
using internal::TorchMessage;
using internal::ToTensor;
using internal::ToVector;
using model::GoalNetArchitecture;

// What must agree between a checkpoint and the trainer resuming it (the
// epoch count may grow, the progress cadence is cosmetic).
std::string ConfigKey(const GoalTrainerConfig& c) {
  const GoalNetArchitecture& a = c.architecture;
  return absl::StrFormat(
      "interaction=%d condition_encoder=%s latent=%d decoder_hidden=%s goal=%d activation=%s "
      "encoder_hidden=%s batch=%d lr=%.17g kl=%.17g seed=%d",
      a.interaction_size, absl::StrJoin(a.condition_encoder, ","), a.latent_size,
      absl::StrJoin(a.decoder_hidden, ","), a.goal_size, nn::ActivationName(a.activation),
      absl::StrJoin(c.encoder_hidden, ","), c.batch_size, c.learning_rate, c.kl_weight, c.seed);
}

// GoalEpochLosses' fields as a checkpoint row.
constexpr int64_t kHistoryColumns = 7;

// The parameter names are the weight file's tensor names
// ("condition_encoder.0.weight", "decoder.3.bias", ...).
struct CvaeImpl : torch::nn::Module {
  explicit CvaeImpl(const GoalTrainerConfig& config) : activation(config.architecture.activation) {
    const GoalNetArchitecture& a = config.architecture;
    const int cond = a.condition_encoder.back();
    internal::RegisterLinears(this, "condition_encoder", a.interaction_size, a.condition_encoder,
                              &condition_encoder);
    const int encoded = internal::RegisterLinears(this, "encoder", a.goal_size + cond,
                                                  config.encoder_hidden, &encoder);
    mu = register_module("encoder_mu", torch::nn::Linear(encoded, a.latent_size));
    logvar = register_module("encoder_logvar", torch::nn::Linear(encoded, a.latent_size));
    std::vector<int> decoder_sizes = a.decoder_hidden;
    decoder_sizes.push_back(a.goal_size);
    internal::RegisterLinears(this, "decoder", a.DecoderInputs(), decoder_sizes, &decoder);
  }

  // Activation after every layer but the last.
  torch::Tensor Run(const Linears& layers, torch::Tensor x) const {
    return internal::RunLinears(layers, activation, std::move(x));
  }
  torch::Tensor Condition(const torch::Tensor& grid_n) const {
    return Run(condition_encoder, grid_n);
  }
  std::pair<torch::Tensor, torch::Tensor> Posterior(const torch::Tensor& goal_n,
                                                    const torch::Tensor& cond) const {
    torch::Tensor h = torch::cat({goal_n, cond}, 1);
    for (const auto& layer : encoder) h = Activated(activation, layer->forward(h));
    return {mu->forward(h), logvar->forward(h)};
  }
  torch::Tensor Decode(const torch::Tensor& z, const torch::Tensor& cond) const {
    return Run(decoder, torch::cat({z, cond}, 1));
  }

  nn::Activation activation;
  Linears condition_encoder, encoder, decoder;
  std::shared_ptr<torch::nn::LinearImpl> mu, logvar;
};
TORCH_MODULE(Cvae);

// Normalised rows of one split.
struct Split {
  torch::Tensor grid;  // [n, interaction]
  torch::Tensor goal;  // [n, goal]
  int64_t size() const { return grid.size(0); }
};

absl::StatusOr<Split> LoadSplit(const model::GoalDatasetReader& dataset, model::Split split,
                                const torch::Tensor& i_mean, const torch::Tensor& i_std,
                                const torch::Tensor& goal_mean, const torch::Tensor& goal_std) {
  SAMP_ASSIGN_OR_RETURN(model::GoalDatasetReader::Arrays arrays, dataset.Load(split));
  const int64_t n = static_cast<int64_t>(arrays.samples);
  const int64_t interaction = i_mean.size(0), goal = goal_mean.size(0);
  Split out;
  out.grid = (torch::from_blob(arrays.grid.data(), {n, interaction}) - i_mean) / i_std;
  out.goal = (torch::from_blob(arrays.goal.data(), {n, goal}) - goal_mean) / goal_std;
  return out;
}

}  // namespace

absl::Status GoalTrainerConfig::Validate() const {
  {
    const absl::Status status = architecture.Validate();
    if (!status.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("GoalTrainerConfig.architecture: ", status.message()));
    }
  }
  if (architecture.interaction_size != model::FeatureLayout::kInteractionSize) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "GoalTrainerConfig.architecture.interaction_size: must be the layout's %d, got %d",
        model::FeatureLayout::kInteractionSize, architecture.interaction_size));
  }
  if (architecture.goal_size != model::FeatureLayout::kGoalNetGoalSize) {
    return absl::InvalidArgumentError(
        absl::StrFormat("GoalTrainerConfig.architecture.goal_size: must be the layout's %d, got %d",
                        model::FeatureLayout::kGoalNetGoalSize, architecture.goal_size));
  }
  SAMP_RETURN_IF_ERROR(
      internal::CheckLayerSizes(encoder_hidden, "GoalTrainerConfig.encoder_hidden", 0));
  if (epochs < 1 || epochs > 100000) {
    return absl::InvalidArgumentError(
        absl::StrFormat("GoalTrainerConfig.epochs: must be in [1, 100000], got %d", epochs));
  }
  if (batch_size < 1 || batch_size > 65536) {
    return absl::InvalidArgumentError(
        absl::StrFormat("GoalTrainerConfig.batch_size: must be in [1, 65536], got %d", batch_size));
  }
  if (!(learning_rate > 0 && learning_rate <= 1)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "GoalTrainerConfig.learning_rate: must be in (0, 1], got %g", learning_rate));
  }
  if (!(kl_weight >= 0 && kl_weight <= 1000)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("GoalTrainerConfig.kl_weight: must be in [0, 1000], got %g", kl_weight));
  }
  if (progress_every < 1) {
    return absl::InvalidArgumentError(
        absl::StrFormat("GoalTrainerConfig.progress_every: must be >= 1, got %d", progress_every));
  }
  return absl::OkStatus();
}

struct GoalTrainer::State {
  explicit State(const GoalTrainerConfig& c) : config(c) {
    torch::manual_seed(c.seed);
    module = Cvae(c);
    optimizer = std::make_unique<torch::optim::Adam>(module->parameters(),
                                                     torch::optim::AdamOptions(c.learning_rate));
  }
  GoalTrainerConfig config;
  Cvae module{nullptr};
  std::unique_ptr<torch::optim::Adam> optimizer;
  model::GoalNetNormalization normalization;
  torch::Tensor i_mean, i_std, goal_mean, goal_std;
  Split train, test;
  int epochs_done = 0;
  std::vector<GoalEpochLosses> history;
};

GoalTrainer::GoalTrainer(std::unique_ptr<State> state) : state_(std::move(state)) {}
GoalTrainer::~GoalTrainer() = default;

absl::StatusOr<std::unique_ptr<GoalTrainer>> GoalTrainer::Create(
    const GoalTrainerConfig& config, const model::GoalDatasetReader& dataset) {
  SAMP_RETURN_IF_ERROR(config.Validate());
  if (dataset.SampleCount(model::Split::kTrain) == 0) {
    return absl::FailedPreconditionError("GoalNet dataset: no training samples");
  }
  internal::UseThreads(1, 1);
  auto state = std::make_unique<State>(config);
  // The statistics the dataset stores are the engine's normalisation:
  // training split only, tiny deviations already replaced by 1.
  const model::GoalStats& stats = dataset.stats();
  state->normalization.i_mean = ToVector(stats.grid.mean);
  state->normalization.i_std = ToVector(stats.grid.stddev);
  state->normalization.goal_mean = ToVector(stats.goal.mean);
  state->normalization.goal_std = ToVector(stats.goal.stddev);
  state->i_mean = ToTensor(stats.grid.mean);
  state->i_std = ToTensor(stats.grid.stddev);
  state->goal_mean = ToTensor(stats.goal.mean);
  state->goal_std = ToTensor(stats.goal.stddev);
  SAMP_ASSIGN_OR_RETURN(state->train, LoadSplit(dataset, model::Split::kTrain, state->i_mean,
                                                state->i_std, state->goal_mean, state->goal_std));
  SAMP_ASSIGN_OR_RETURN(state->test, LoadSplit(dataset, model::Split::kTest, state->i_mean,
                                               state->i_std, state->goal_mean, state->goal_std));
  return std::unique_ptr<GoalTrainer>(new GoalTrainer(std::move(state)));
}

const GoalTrainerConfig& GoalTrainer::config() const { return state_->config; }
int GoalTrainer::epochs_done() const { return state_->epochs_done; }
const std::vector<GoalEpochLosses>& GoalTrainer::history() const { return state_->history; }

absl::StatusOr<GoalEpochLosses> GoalTrainer::TrainEpoch(std::ostream* progress) {
  State& s = *state_;
  if (s.epochs_done >= s.config.epochs) {
    return absl::FailedPreconditionError(
        absl::StrFormat("GoalTrainer: all %d epochs are done", s.config.epochs));
  }
  const auto start = std::chrono::steady_clock::now();
  const int epoch = s.epochs_done + 1;
  const uint64_t seed = EpochSeed(s.config.seed, epoch);
  torch::manual_seed(seed);
  base::SeededRandom random(seed);
  const int64_t n = s.train.size();
  std::vector<int64_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  for (int64_t i = n - 1; i > 0; --i) {
    std::swap(order[i], order[random.UniformInt(0, static_cast<int>(i))]);
  }
  const torch::Tensor permutation = torch::tensor(order, torch::kInt64);
  const int64_t batch = s.config.batch_size;
  const int64_t batches = (n + batch - 1) / batch;
  double recon_sum = 0, kl_sum = 0;
  int64_t seen = 0;
  s.module->train();
  for (int64_t b = 0; b < batches; ++b) {
    const int64_t first = b * batch, count = std::min(batch, n - first);
    const torch::Tensor rows = permutation.narrow(0, first, count);
    const torch::Tensor grid = s.train.grid.index_select(0, rows);
    const torch::Tensor goal = s.train.goal.index_select(0, rows);
    const torch::Tensor cond = s.module->Condition(grid);
    auto [mu, logvar] = s.module->Posterior(goal, cond);
    const torch::Tensor z = mu + torch::exp(0.5 * logvar) * torch::randn_like(mu);
    const torch::Tensor decoded = s.module->Decode(z, cond);
    const torch::Tensor recon = torch::mse_loss(decoded, goal);
    const torch::Tensor kl = (-0.5 * (1 + logvar - mu.pow(2) - logvar.exp())).mean();
    const torch::Tensor loss = recon + s.config.kl_weight * kl;
    s.optimizer->zero_grad();
    loss.backward();
    s.optimizer->step();
    recon_sum += recon.item<double>() * count;
    kl_sum += kl.item<double>() * count;
    seen += count;
    if (progress != nullptr && ((b + 1) % s.config.progress_every == 0 || b + 1 == batches)) {
      *progress << absl::StrFormat("\rgoalnet epoch %d/%d %s batch %d/%d  recon %.5f  kl %.5f",
                                   epoch, s.config.epochs,
                                   base::ProgressBar(static_cast<double>(b + 1) / batches, 20),
                                   b + 1, batches, recon_sum / seen, kl_sum / seen)
                << std::flush;
    }
  }
  GoalEpochLosses losses;
  losses.epoch = epoch;
  losses.train_recon = recon_sum / seen;
  losses.train_kl = kl_sum / seen;
  const GoalTestErrors test = EvaluateTest();
  losses.test_recon = test.recon;
  losses.test_position_m = test.position_m;
  losses.test_angle_deg = test.angle_deg;
  losses.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress != nullptr) {
    *progress << absl::StrFormat("  test %.5f (%.2f cm, %.2f deg)  %.2f s\n", losses.test_recon,
                                 100 * losses.test_position_m, losses.test_angle_deg,
                                 losses.seconds)
              << std::flush;
  }
  s.epochs_done = epoch;
  s.history.push_back(losses);
  return losses;
}

GoalTestErrors GoalTrainer::EvaluateTest() {
  State& s = *state_;
  GoalTestErrors errors;
  const int64_t n = s.test.size();
  if (n == 0) return errors;
  torch::NoGradGuard no_grad;
  s.module->eval();
  double squares = 0, distances = 0, angles = 0;
  constexpr int64_t kChunk = 1024;
  constexpr double kDegrees = 57.29577951308232;
  for (int64_t first = 0; first < n; first += kChunk) {
    const int64_t count = std::min(kChunk, n - first);
    const torch::Tensor grid = s.test.grid.narrow(0, first, count);
    const torch::Tensor goal = s.test.goal.narrow(0, first, count);
    const torch::Tensor cond = s.module->Condition(grid);
    const torch::Tensor mu = s.module->Posterior(goal, cond).first;
    const torch::Tensor decoded = s.module->Decode(mu, cond);
    squares += (decoded - goal).pow(2).sum().item<double>();
    // kGoalNetGoal: position 3, then forward 3.
    const torch::Tensor predicted = decoded * s.goal_std + s.goal_mean;
    const torch::Tensor truth = goal * s.goal_std + s.goal_mean;
    distances +=
        (predicted.narrow(1, 0, 3) - truth.narrow(1, 0, 3)).norm(2, 1).sum().item<double>();
    const torch::Tensor a = torch::nn::functional::normalize(
        predicted.narrow(1, 3, 3), torch::nn::functional::NormalizeFuncOptions().dim(1));
    const torch::Tensor b = torch::nn::functional::normalize(
        truth.narrow(1, 3, 3), torch::nn::functional::NormalizeFuncOptions().dim(1));
    angles += torch::acos((a * b).sum(1).clamp(-1, 1)).sum().item<double>() * kDegrees;
  }
  errors.recon = squares / static_cast<double>(n * s.test.goal.size(1));
  errors.position_m = distances / static_cast<double>(n);
  errors.angle_deg = angles / static_cast<double>(n);
  return errors;
}

absl::Status GoalTrainer::SaveCheckpoint(const std::string& path) const {
  const State& s = *state_;
  std::vector<std::vector<double>> history;
  for (const GoalEpochLosses& l : s.history) {
    history.push_back({static_cast<double>(l.epoch), l.train_recon, l.train_kl, l.test_recon,
                       l.test_position_m, l.test_angle_deg, l.seconds});
  }
  return internal::SaveCheckpoint(path, *s.module, *s.optimizer, s.epochs_done, history,
                                  kHistoryColumns, ConfigKey(s.config));
}

absl::Status GoalTrainer::LoadCheckpoint(const std::string& path) {
  State& s = *state_;
  SAMP_ASSIGN_OR_RETURN(std::vector<std::vector<double>> rows,
                        internal::LoadCheckpoint(path, ConfigKey(s.config), kHistoryColumns,
                                                 s.module.ptr().get(), s.optimizer.get()));
  s.history.clear();
  for (const std::vector<double>& row : rows) {
    s.history.push_back({static_cast<int>(row[0]), row[1], row[2], row[3], row[4], row[5], row[6]});
  }
  s.epochs_done = static_cast<int>(s.history.size());
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<const model::GoalNet>> GoalTrainer::Export() const {
  const State& s = *state_;
  model::GoalNetWeights weights;
  for (const auto& l : s.module->condition_encoder)
    weights.condition_encoder.push_back(internal::ToDense(*l));
  for (const auto& l : s.module->decoder) weights.decoder.push_back(internal::ToDense(*l));
  return model::GoalNet::Create(s.config.architecture, std::move(weights), s.normalization);
}

absl::StatusOr<nn::Matrix> GoalTrainer::TorchDecode(const nn::Vector& grid,
                                                    const nn::Matrix& z) const {
  const State& s = *state_;
  const GoalNetArchitecture& a = s.config.architecture;
  if (grid.size() != a.interaction_size) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "TorchDecode: grid has %d values, expected %d", grid.size(), a.interaction_size));
  }
  if (z.rows() != a.latent_size) {
    return absl::InvalidArgumentError(
        absl::StrFormat("TorchDecode: z has %d rows, expected %d", z.rows(), a.latent_size));
  }
  torch::NoGradGuard no_grad;
  const int64_t count = z.cols();
  const torch::Tensor grid_n =
      (torch::from_blob(const_cast<float*>(grid.data()), {1, grid.size()}) - s.i_mean) / s.i_std;
  const torch::Tensor cond = s.module->Condition(grid_n).expand({count, -1});
  // A column-major latent x count matrix is a row-major count x latent tensor.
  const torch::Tensor zt = torch::from_blob(const_cast<float*>(z.data()), {count, z.rows()});
  const torch::Tensor goals = (s.module->Decode(zt, cond) * s.goal_std + s.goal_mean).contiguous();
  nn::Matrix out(a.goal_size, count);
  std::copy_n(goals.data_ptr<float>(), out.size(), out.data());
  return out;
}

std::vector<float> GoalTrainer::Parameters() const {
  return internal::FlatParameters(*state_->module);
}

namespace {

absl::Status WriteCsv(const std::string& path, const std::vector<GoalEpochLosses>& history) {
  return internal::WriteTextAtomically(path, [&](std::ostream& out) {
    out << "epoch,train_recon,train_kl,test_recon,test_position_cm,test_angle_deg,seconds\n";
    for (const GoalEpochLosses& l : history) {
      out << absl::StrFormat("%d,%.8g,%.8g,%.8g,%.4f,%.4f,%.4f\n", l.epoch, l.train_recon,
                             l.train_kl, l.test_recon, 100 * l.test_position_m, l.test_angle_deg,
                             l.seconds);
    }
  });
}

}  // namespace

absl::StatusOr<GoalTrainingResult> TrainGoalNet(const GoalTrainerConfig& config,
                                                const std::string& dataset_path,
                                                const std::string& out_dir, bool resume,
                                                std::ostream* progress) {
  const auto start = std::chrono::steady_clock::now();
  SAMP_RETURN_IF_ERROR(config.Validate());
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<const model::GoalDatasetReader> dataset,
                        model::GoalDatasetReader::Open(dataset_path));
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<GoalTrainer> trainer,
                        GoalTrainer::Create(config, *dataset));
  return internal::RunEpochs<GoalTrainingResult>(
      "goalnet", trainer.get(), config.epochs, out_dir, "goalnet.safetensors", resume, progress,
      [&](const std::string& csv) -> absl::Status {
        SAMP_RETURN_IF_ERROR(WriteCsv(csv, trainer->history()));
        return WriteLossPlot(csv, out_dir + "/losses.png", GoalNetLossPlot());
      },
      start);
}

}  // namespace samp::training
