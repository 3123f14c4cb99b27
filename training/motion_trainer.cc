#include "training/motion_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "core/base/progress_bar.h"
#include "core/base/seeded_random.h"
#include "core/base/status_macros.h"
#include "core/model/feature_layout.h"
#include "core/model/motion_state.h"
#include "training/epoch_loop.h"
#include "training/loss_plot.h"
#include "training/rollout_feedback.h"
#include "training/torch_support.h"

namespace samp::training {
namespace {

using model::FeatureLayout;
using model::MotionNetArchitecture;
namespace ti = internal;

constexpr int kState = FeatureLayout::kMotionSize;
constexpr int kInteraction = FeatureLayout::kInteractionSize;

// What must agree between a checkpoint and the trainer resuming it: all
// that shapes the weights, except the epoch count (a run may be extended;
// the schedules are then those of the new count from the next epoch on) and
// the cosmetic or measuring fields.
std::string ConfigKey(const MotionTrainerConfig& c) {
  const MotionNetArchitecture& a = c.architecture;
  return absl::StrFormat(
      "state=%d interaction=%d latent=%d experts=%d interaction_encoder=%s gating_hidden=%s "
      "expert_hidden=%s activations=%s,%s,%s encoder_state=%s encoder_interaction=%s batch=%d "
      "rollout=%d lr=%.17g final_share=%.17g kl=%.17g c1=%d c2=%d windows=%d threads=%d "
      "seed=%d",
      a.state_size, a.interaction_size, a.latent_size, a.experts,
      absl::StrJoin(a.interaction_encoder, ","), absl::StrJoin(a.gating_hidden, ","),
      absl::StrJoin(a.expert_hidden, ","), nn::ActivationName(a.interaction_encoder_activation),
      nn::ActivationName(a.gating_activation), nn::ActivationName(a.expert_activation),
      absl::StrJoin(c.encoder_state_hidden, ","), absl::StrJoin(c.encoder_interaction_hidden, ","),
      c.batch_size, c.rollout_length, c.learning_rate, c.final_learning_rate_share, c.kl_weight,
      c.sampling_start_epoch, c.sampling_full_epoch, c.max_windows_per_epoch, c.threads, c.seed);
}

// One mixture-of-experts layer, stacked: weight [K, out, in], bias [K, out];
// every expert evaluated for the whole batch in one product, then blended
// per row by the gating weights (what core/nn's ApplyStacked computes).
struct MixtureImpl : torch::nn::Module {
  MixtureImpl(int experts, int outputs, int inputs) {
    // The authors' expert initialisation (method.md), biases zero.
    const double bound = std::sqrt(6.0 / (static_cast<double>(inputs) * outputs));
    weight = register_parameter("weight",
                                torch::empty({experts, outputs, inputs}).uniform_(-bound, bound));
    bias = register_parameter("bias", torch::zeros({experts, outputs}));
  }
  // x [B, in], gating [B, K] -> [B, out].
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& gating) {
    const int64_t k = weight.size(0), out = weight.size(1), in = weight.size(2);
    const torch::Tensor all =
        torch::addmm(bias.reshape({k * out}), x, weight.reshape({k * out, in}).t());
    return torch::bmm(gating.unsqueeze(1), all.view({x.size(0), k, out})).squeeze(1);
  }
  torch::Tensor weight, bias;
};
TORCH_MODULE(Mixture);

// The parameter names are the weight file's tensor names where the engine
// has the layer ("interaction_encoder.0.weight", "prediction.2.bias", ...).
struct MotionCvaeImpl : torch::nn::Module {
  explicit MotionCvaeImpl(const MotionTrainerConfig& config) : a(config.architecture) {
    const int state_out = ti::RegisterLinears(this, "encoder_state", 2 * a.state_size,
                                              config.encoder_state_hidden, &encoder_state);
    const int interaction_out =
        ti::RegisterLinears(this, "encoder_interaction", a.interaction_size,
                            config.encoder_interaction_hidden, &encoder_interaction);
    mu = register_module("encoder_mu",
                         torch::nn::Linear(state_out + interaction_out, a.latent_size));
    logvar = register_module("encoder_logvar",
                             torch::nn::Linear(state_out + interaction_out, a.latent_size));
    ti::RegisterLinears(this, "interaction_encoder", a.interaction_size, a.interaction_encoder,
                        &interaction_encoder);
    std::vector<int> gating_sizes = a.gating_hidden;
    gating_sizes.push_back(a.experts);
    ti::RegisterLinears(this, "gating", a.GatingInputs(), gating_sizes, &gating);
    torch::nn::ModuleList list = register_module("prediction", torch::nn::ModuleList());
    const int layers = static_cast<int>(a.expert_hidden.size()) + 1;
    for (int l = 0; l < layers; ++l) {
      const int outputs = l + 1 < layers ? a.expert_hidden[l] : a.state_size;
      list->push_back(Mixture(a.experts, outputs, a.ExpertInputs(l)));
      prediction.push_back(list->ptr<MixtureImpl>(list->size() - 1));
    }
  }

  std::pair<torch::Tensor, torch::Tensor> Posterior(const torch::Tensor& x_n,
                                                    const torch::Tensor& y_n,
                                                    const torch::Tensor& i_n) const {
    const torch::Tensor s = ti::RunLinears(encoder_state, nn::Activation::kElu,
                                           torch::cat({x_n, y_n}, 1), /*activate_last=*/true);
    const torch::Tensor e = ti::RunLinears(encoder_interaction, nn::Activation::kElu, i_n,
                                           /*activate_last=*/true);
    const torch::Tensor h = torch::cat({s, e}, 1);
    return {mu->forward(h), logvar->forward(h)};
  }

  // The engine's decoder (core/model/motion_net.h), normalised in and out.
  torch::Tensor Decode(const torch::Tensor& x_n, const torch::Tensor& i_n,
                       const torch::Tensor& z) const {
    const torch::Tensor encoded = ti::RunLinears(
        interaction_encoder, a.interaction_encoder_activation, i_n, /*activate_last=*/true);
    const torch::Tensor g =
        torch::softmax(ti::RunLinears(gating, a.gating_activation, torch::cat({z, x_n}, 1)), 1);
    torch::Tensor h = prediction[0]->forward(torch::cat({z, x_n, encoded}, 1), g);
    for (size_t l = 1; l < prediction.size(); ++l) {
      h = prediction[l]->forward(torch::cat({z, ti::Activated(a.expert_activation, h)}, 1), g);
    }
    return h;
  }

  MotionNetArchitecture a;
  ti::Linears encoder_state, encoder_interaction, interaction_encoder, gating;
  std::shared_ptr<torch::nn::LinearImpl> mu, logvar;
  std::vector<std::shared_ptr<MixtureImpl>> prediction;
};
TORCH_MODULE(MotionCvae);

// MotionEpochLosses' fields as a checkpoint row.
constexpr int64_t kHistoryColumns = 8;

// A split's frames as stored (raw; normalised per batch), and where its
// sequences start.
struct Frames {
  model::MotionDatasetReader::Arrays arrays;
  std::vector<std::pair<uint64_t, uint64_t>> sequences;  // first frame, frame count
  uint64_t size() const { return arrays.frames; }
  const float* x(uint64_t f) const { return arrays.x.data() + f * kState; }
  const float* y(uint64_t f) const { return arrays.y.data() + f * kState; }
  // Frame f's I, rebuilt from its grid and root into `out` (kInteraction
  // floats): the dataset keeps I as what it is made of (docs/datasets.md).
  void i(uint64_t f, float* out) const {
    arrays.Interaction(f, absl::MakeSpan(out, static_cast<size_t>(kInteraction)));
  }
};

absl::StatusOr<Frames> LoadFrames(const model::MotionDatasetReader& dataset, model::Split split) {
  Frames frames;
  SAMP_ASSIGN_OR_RETURN(frames.arrays, dataset.Load(split));
  const auto& a = frames.arrays;
  for (uint64_t f = 0; f < a.frames; ++f) {
    if (f == 0 || a.sequence[f] != a.sequence[f - 1]) frames.sequences.push_back({f, 0});
    ++frames.sequences.back().second;
  }
  return frames;
}

struct Window {
  uint64_t first = 0;
  int length = 0;
};

// The pose block's joint positions of normalised rows, denormalised: [B, 22, 3].
torch::Tensor JointPositions(const torch::Tensor& y_n, const torch::Tensor& mean,
                             const torch::Tensor& stddev) {
  const torch::Tensor pose =
      (y_n * stddev + mean).narrow(1, FeatureLayout::kPose.offset, FeatureLayout::kPose.size());
  return pose.view({y_n.size(0), FeatureLayout::kJoints, FeatureLayout::kPose.stride})
      .narrow(2, FeatureLayout::kPosePosition, 3);
}

std::string Duration(double seconds) {
  const int s = static_cast<int>(std::max(0.0, seconds));
  return absl::StrFormat("%d:%02d:%02d", s / 3600, s / 60 % 60, s % 60);
}

}  // namespace

absl::Status MotionTrainerConfig::Validate() const {
  if (const absl::Status status = architecture.Validate(); !status.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("MotionTrainerConfig.architecture: ", status.message()));
  }
  if (architecture.state_size != kState) {
    return absl::InvalidArgumentError(
        absl::StrFormat("MotionTrainerConfig.architecture.state_size: must be the layout's %d, "
                        "got %d",
                        kState, architecture.state_size));
  }
  if (architecture.interaction_size != kInteraction) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "MotionTrainerConfig.architecture.interaction_size: must be the layout's %d, got %d",
        kInteraction, architecture.interaction_size));
  }
  SAMP_RETURN_IF_ERROR(internal::CheckLayerSizes(encoder_state_hidden,
                                                 "MotionTrainerConfig.encoder_state_hidden", 1));
  SAMP_RETURN_IF_ERROR(internal::CheckLayerSizes(
      encoder_interaction_hidden, "MotionTrainerConfig.encoder_interaction_hidden", 1));
  auto in_range = [](const char* field, int value, int min, int max) -> absl::Status {
    if (value < min || value > max) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "MotionTrainerConfig.%s: must be in [%d, %d], got %d", field, min, max, value));
    }
    return absl::OkStatus();
  };
  SAMP_RETURN_IF_ERROR(in_range("epochs", epochs, 1, 100000));
  SAMP_RETURN_IF_ERROR(in_range("batch_size", batch_size, 1, 65536));
  SAMP_RETURN_IF_ERROR(in_range("rollout_length", rollout_length, 1, 10000));
  // Beyond `epochs` is allowed: a shortened trial of a config trains on the truth only.
  SAMP_RETURN_IF_ERROR(in_range("sampling_start_epoch", sampling_start_epoch, 0, 100000));
  SAMP_RETURN_IF_ERROR(
      in_range("sampling_full_epoch", sampling_full_epoch, sampling_start_epoch, 100000));
  SAMP_RETURN_IF_ERROR(in_range("max_windows_per_epoch", max_windows_per_epoch, 0, 1 << 30));
  SAMP_RETURN_IF_ERROR(in_range("max_test_frames", max_test_frames, 0, 1 << 30));
  SAMP_RETURN_IF_ERROR(in_range("threads", threads, 1, 64));
  SAMP_RETURN_IF_ERROR(in_range("progress_every", progress_every, 1, 1 << 30));
  if (!(learning_rate > 0 && learning_rate <= 1)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "MotionTrainerConfig.learning_rate: must be in (0, 1], got %g", learning_rate));
  }
  if (!(final_learning_rate_share > 0 && final_learning_rate_share <= 1)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("MotionTrainerConfig.final_learning_rate_share: must be in (0, 1], got %g",
                        final_learning_rate_share));
  }
  if (!(kl_weight >= 0 && kl_weight <= 1000)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("MotionTrainerConfig.kl_weight: must be in [0, 1000], got %g", kl_weight));
  }
  return absl::OkStatus();
}

double MotionTrainerConfig::SamplingProbability(int epoch) const {
  if (epoch <= sampling_start_epoch) return 0;
  if (epoch >= sampling_full_epoch) return 1;
  return static_cast<double>(epoch - sampling_start_epoch) /
         (sampling_full_epoch - sampling_start_epoch);
}

double MotionTrainerConfig::LearningRate(int epoch) const {
  if (epochs == 1) return learning_rate;
  const double progress = static_cast<double>(epoch - 1) / (epochs - 1);
  return learning_rate * (1 - (1 - final_learning_rate_share) * progress);
}

struct MotionTrainer::State {
  explicit State(const MotionTrainerConfig& c) : config(c) {
    torch::manual_seed(c.seed);
    module = MotionCvae(c);
    optimizer = std::make_unique<torch::optim::Adam>(module->parameters(),
                                                     torch::optim::AdamOptions(c.learning_rate));
  }
  MotionTrainerConfig config;
  MotionCvae module{nullptr};
  std::unique_ptr<torch::optim::Adam> optimizer;
  model::MotionNetNormalization normalization;
  torch::Tensor x_mean, x_std, y_mean, y_std, i_mean, i_std;
  Frames train, test;
  int epochs_done = 0;
  std::vector<MotionEpochLosses> history;

  torch::Tensor NormX(const torch::Tensor& x) const { return (x - x_mean) / x_std; }
  torch::Tensor NormY(const torch::Tensor& y) const { return (y - y_mean) / y_std; }
  torch::Tensor NormI(const torch::Tensor& i) const { return (i - i_mean) / i_std; }
  void Evaluate(MotionEpochLosses* losses);
};

MotionTrainer::MotionTrainer(std::unique_ptr<State> state) : state_(std::move(state)) {}
MotionTrainer::~MotionTrainer() = default;

absl::StatusOr<std::unique_ptr<MotionTrainer>> MotionTrainer::Create(
    const MotionTrainerConfig& config, const model::MotionDatasetReader& dataset) {
  SAMP_RETURN_IF_ERROR(config.Validate());
  if (dataset.FrameCount(model::Split::kTrain) == 0) {
    return absl::FailedPreconditionError("MotionNet dataset: no training frames");
  }
  ti::UseThreads(config.threads, 1);
  auto state = std::make_unique<State>(config);
  // The stored statistics are the engine's normalisation (training split,
  // tiny deviations already 1).
  const model::MotionStats& stats = dataset.stats();
  model::MotionNetNormalization& n = state->normalization;
  n.x_mean = ti::ToVector(stats.x.mean);
  n.x_std = ti::ToVector(stats.x.stddev);
  n.y_mean = ti::ToVector(stats.y.mean);
  n.y_std = ti::ToVector(stats.y.stddev);
  n.i_mean = ti::ToVector(stats.interaction.mean);
  n.i_std = ti::ToVector(stats.interaction.stddev);
  state->x_mean = ti::ToTensor(stats.x.mean);
  state->x_std = ti::ToTensor(stats.x.stddev);
  state->y_mean = ti::ToTensor(stats.y.mean);
  state->y_std = ti::ToTensor(stats.y.stddev);
  state->i_mean = ti::ToTensor(stats.interaction.mean);
  state->i_std = ti::ToTensor(stats.interaction.stddev);
  SAMP_ASSIGN_OR_RETURN(state->train, LoadFrames(dataset, model::Split::kTrain));
  SAMP_ASSIGN_OR_RETURN(state->test, LoadFrames(dataset, model::Split::kTest));
  return std::unique_ptr<MotionTrainer>(new MotionTrainer(std::move(state)));
}

const MotionTrainerConfig& MotionTrainer::config() const { return state_->config; }
int MotionTrainer::epochs_done() const { return state_->epochs_done; }
const std::vector<MotionEpochLosses>& MotionTrainer::history() const { return state_->history; }

absl::StatusOr<MotionEpochLosses> MotionTrainer::TrainEpoch(std::ostream* progress) {
  State& s = *state_;
  const MotionTrainerConfig& c = s.config;
  if (s.epochs_done >= c.epochs) {
    return absl::FailedPreconditionError(
        absl::StrFormat("MotionTrainer: all %d epochs are done", c.epochs));
  }
  const auto start = std::chrono::steady_clock::now();
  const int epoch = s.epochs_done + 1;
  const uint64_t seed = ti::EpochSeed(c.seed, epoch);
  torch::manual_seed(seed);
  base::SeededRandom random(seed);
  const double p_feed = c.SamplingProbability(epoch);
  const double lr = c.LearningRate(epoch);
  for (auto& group : s.optimizer->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }

  // Every sequence cut into windows from a random phase, then shuffled.
  const int length = c.rollout_length;
  std::vector<Window> windows;
  for (const auto& [first, count] : s.train.sequences) {
    const int phase = random.UniformInt(0, length - 1);
    uint64_t at = first;
    const uint64_t end = first + count;
    if (phase > 0) {
      const int head = static_cast<int>(std::min<uint64_t>(phase, count));
      windows.push_back({at, head});
      at += head;
    }
    for (; at < end; at += length) {
      windows.push_back({at, static_cast<int>(std::min<uint64_t>(length, end - at))});
    }
  }
  for (size_t w = windows.size(); w > 1; --w) {
    std::swap(windows[w - 1], windows[random.UniformInt(0, static_cast<int>(w - 1))]);
  }
  if (c.max_windows_per_epoch > 0 &&
      windows.size() > static_cast<size_t>(c.max_windows_per_epoch)) {
    windows.resize(c.max_windows_per_epoch);
  }
  uint64_t epoch_frames = 0;
  for (const Window& w : windows) epoch_frames += w.length;

  const int64_t batch = c.batch_size;
  const int64_t batches = (static_cast<int64_t>(windows.size()) + batch - 1) / batch;
  // Per batch slot: the fed-back input, when the window is off the truth.
  std::vector<float> fed_x(batch * kState), fed_i(batch * kInteraction), next_i(kInteraction);
  std::vector<RolloutTracker> trackers(batch);
  std::vector<float> xb, yb, ib;
  std::vector<int64_t> active;
  double recon_sum = 0, kl_sum = 0;
  uint64_t seen = 0;
  int64_t steps = 0;
  s.module->train();
  for (int64_t b = 0; b < batches; ++b) {
    const int64_t first = b * batch;
    const int64_t count = std::min<int64_t>(batch, static_cast<int64_t>(windows.size()) - first);
    int longest = 0;
    for (int64_t r = 0; r < count; ++r) {
      trackers[r].TakeTruth();
      longest = std::max(longest, windows[first + r].length);
    }
    for (int t = 0; t < longest; ++t) {
      active.clear();
      for (int64_t r = 0; r < count; ++r) {
        if (t < windows[first + r].length) active.push_back(r);
      }
      const int64_t n = static_cast<int64_t>(active.size());
      xb.resize(n * kState);
      yb.resize(n * kState);
      ib.resize(n * kInteraction);
      for (int64_t a = 0; a < n; ++a) {
        const int64_t r = active[a];
        const uint64_t f = windows[first + r].first + t;
        const bool truth = trackers[r].on_truth();
        std::copy_n(truth ? s.train.x(f) : &fed_x[r * kState], kState, &xb[a * kState]);
        if (truth) {
          s.train.i(f, &ib[a * kInteraction]);
        } else {
          std::copy_n(&fed_i[r * kInteraction], kInteraction, &ib[a * kInteraction]);
        }
        std::copy_n(s.train.y(f), kState, &yb[a * kState]);
      }
      const torch::Tensor x_n = s.NormX(torch::from_blob(xb.data(), {n, kState}));
      const torch::Tensor y_n = s.NormY(torch::from_blob(yb.data(), {n, kState}));
      const torch::Tensor i_n = s.NormI(torch::from_blob(ib.data(), {n, kInteraction}));
      auto [mu, logvar] = s.module->Posterior(x_n, y_n, i_n);
      const torch::Tensor z = mu + torch::exp(0.5 * logvar) * torch::randn_like(mu);
      const torch::Tensor predicted = s.module->Decode(x_n, i_n, z);
      const torch::Tensor recon = (predicted - y_n).pow(2).sum(1).mean();
      const torch::Tensor kl = (-0.5 * (1 + logvar - mu.pow(2) - logvar.exp())).sum(1).mean();
      const torch::Tensor loss = recon + c.kl_weight * kl;
      s.optimizer->zero_grad();
      loss.backward();
      s.optimizer->step();
      recon_sum += recon.item<double>() * n;
      kl_sum += kl.item<double>() * n;
      seen += n;
      ++steps;

      // Scheduled sampling: which windows take their own prediction as
      // the next input.
      if (t + 1 < longest && p_feed > 0) {
        const torch::Tensor y_raw = (predicted.detach() * s.y_std + s.y_mean).contiguous();
        const float* y_pred = y_raw.data_ptr<float>();
        for (int64_t a = 0; a < n; ++a) {
          const int64_t r = active[a];
          if (t + 1 >= windows[first + r].length) continue;
          if (random.Uniform() >= p_feed) {
            trackers[r].TakeTruth();
            continue;
          }
          const uint64_t f = windows[first + r].first + t;
          s.train.i(f + 1, next_i.data());
          trackers[r].FeedBack(absl::MakeConstSpan(y_pred + a * kState, kState),
                               absl::MakeConstSpan(s.train.y(f), kState),
                               absl::MakeConstSpan(next_i.data(), kInteraction),
                               /*truth_holds=*/false, absl::MakeSpan(&fed_x[r * kState], kState),
                               absl::MakeSpan(&fed_i[r * kInteraction], kInteraction));
        }
      }
      if (progress != nullptr && steps % c.progress_every == 0) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double rate = seen / std::max(elapsed, 1e-9);
        *progress << absl::StrFormat(
                         "\rmotionnet epoch %d/%d %s batch %d/%d  recon %.4f  kl %.4f  p %.2f  "
                         "%.0f frames/s  epoch left %s  ",
                         epoch, c.epochs,
                         base::ProgressBar(static_cast<double>(seen) / epoch_frames, 20), b + 1,
                         batches, recon_sum / seen, kl_sum / seen, p_feed, rate,
                         Duration((epoch_frames - seen) / rate))
                  << std::flush;
      }
    }
  }
  MotionEpochLosses losses;
  losses.epoch = epoch;
  losses.train_recon = seen > 0 ? recon_sum / seen : 0;
  losses.train_kl = seen > 0 ? kl_sum / seen : 0;
  losses.sampling_probability = p_feed;
  losses.learning_rate = lr;
  s.Evaluate(&losses);
  losses.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress != nullptr) {
    *progress << absl::StrFormat(
                     "\rmotionnet epoch %d/%d  train recon %.4f  kl %.4f  test recon %.4f "
                     "(joints %.2f cm)  p %.2f  lr %.3g  %s\n",
                     epoch, c.epochs, losses.train_recon, losses.train_kl, losses.test_recon,
                     losses.test_joint_cm, p_feed, lr, Duration(losses.seconds))
              << std::flush;
  }
  s.epochs_done = epoch;
  s.history.push_back(losses);
  return losses;
}

void MotionTrainer::State::Evaluate(MotionEpochLosses* losses) {
  const uint64_t total = test.size();
  if (total == 0) return;
  const uint64_t wanted =
      config.max_test_frames > 0 ? std::min<uint64_t>(total, config.max_test_frames) : total;
  torch::NoGradGuard no_grad;
  module->eval();
  constexpr int64_t kChunk = 512;
  std::vector<float> xb, yb, ib;
  double squares = 0, joint_m = 0;
  for (uint64_t done = 0; done < wanted; done += kChunk) {
    const int64_t n = static_cast<int64_t>(std::min<uint64_t>(kChunk, wanted - done));
    xb.resize(n * kState);
    yb.resize(n * kState);
    ib.resize(n * kInteraction);
    for (int64_t a = 0; a < n; ++a) {
      // Evenly spaced over the split.
      const uint64_t f = (done + a) * total / wanted;
      std::copy_n(test.x(f), kState, &xb[a * kState]);
      std::copy_n(test.y(f), kState, &yb[a * kState]);
      test.i(f, &ib[a * kInteraction]);
    }
    const torch::Tensor x_n = NormX(torch::from_blob(xb.data(), {n, kState}));
    const torch::Tensor y_n = NormY(torch::from_blob(yb.data(), {n, kState}));
    const torch::Tensor i_n = NormI(torch::from_blob(ib.data(), {n, kInteraction}));
    const torch::Tensor mu = module->Posterior(x_n, y_n, i_n).first;
    const torch::Tensor predicted = module->Decode(x_n, i_n, mu);
    squares += (predicted - y_n).pow(2).sum().item<double>();
    joint_m += (JointPositions(predicted, y_mean, y_std) - JointPositions(y_n, y_mean, y_std))
                   .norm(2, 2)
                   .mean(1)
                   .sum()
                   .item<double>();
  }
  losses->test_recon = squares / wanted;
  losses->test_joint_cm = 100 * joint_m / wanted;
}

absl::Status MotionTrainer::SaveCheckpoint(const std::string& path) const {
  const State& s = *state_;
  std::vector<std::vector<double>> history;
  for (const MotionEpochLosses& l : s.history) {
    history.push_back({static_cast<double>(l.epoch), l.train_recon, l.train_kl, l.test_recon,
                       l.test_joint_cm, l.sampling_probability, l.learning_rate, l.seconds});
  }
  return ti::SaveCheckpoint(path, *s.module, *s.optimizer, s.epochs_done, history, kHistoryColumns,
                            ConfigKey(s.config));
}

absl::Status MotionTrainer::LoadCheckpoint(const std::string& path) {
  State& s = *state_;
  SAMP_ASSIGN_OR_RETURN(std::vector<std::vector<double>> rows,
                        ti::LoadCheckpoint(path, ConfigKey(s.config), kHistoryColumns,
                                           s.module.ptr().get(), s.optimizer.get()));
  s.history.clear();
  for (const std::vector<double>& row : rows) {
    s.history.push_back(
        {static_cast<int>(row[0]), row[1], row[2], row[3], row[4], row[5], row[6], row[7]});
  }
  s.epochs_done = static_cast<int>(s.history.size());
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<const model::MotionNet>> MotionTrainer::Export() const {
  const State& s = *state_;
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  model::MotionNetWeights weights;
  for (const auto& l : s.module->interaction_encoder) {
    weights.interaction_encoder.push_back(ti::ToDense(*l));
  }
  for (const auto& l : s.module->gating) weights.gating.push_back(ti::ToDense(*l));
  for (const auto& l : s.module->prediction) {
    const torch::Tensor w = l->weight.detach().contiguous();
    const torch::Tensor b = l->bias.detach().contiguous();
    const int64_t k = w.size(0), out = w.size(1), in = w.size(2);
    nn::Mixture mixture;
    // [K, out, in] row-major is the (K * out) x in stack, expert k's rows
    // k * out ..; [K, out] row-major is out x K column-major.
    mixture.stacked_weight = Eigen::Map<const RowMajor>(w.data_ptr<float>(), k * out, in);
    mixture.biases = Eigen::Map<const nn::Matrix>(b.data_ptr<float>(), out, k);
    weights.prediction.push_back(std::move(mixture));
  }
  return model::MotionNet::Create(s.config.architecture, std::move(weights), s.normalization);
}

absl::StatusOr<nn::Matrix> MotionTrainer::TorchEvaluate(const nn::Matrix& x_raw,
                                                        const nn::Matrix& i_raw,
                                                        const nn::Matrix& z) const {
  const State& s = *state_;
  const MotionNetArchitecture& a = s.config.architecture;
  const int64_t count = x_raw.cols();
  if (x_raw.rows() != a.state_size || i_raw.rows() != a.interaction_size ||
      z.rows() != a.latent_size || i_raw.cols() != count || z.cols() != count) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "TorchEvaluate: shapes x %dx%d, i %dx%d, z %dx%d do not match the architecture "
        "(%d, %d, %d rows, equal columns)",
        x_raw.rows(), x_raw.cols(), i_raw.rows(), i_raw.cols(), z.rows(), z.cols(), a.state_size,
        a.interaction_size, a.latent_size));
  }
  torch::NoGradGuard no_grad;
  // A column-major rows x count matrix is a row-major count x rows tensor.
  auto view = [count](const nn::Matrix& m) {
    return torch::from_blob(const_cast<float*>(m.data()), {count, m.rows()});
  };
  const torch::Tensor y =
      (s.module->Decode(s.NormX(view(x_raw)), s.NormI(view(i_raw)), view(z)) * s.y_std + s.y_mean)
          .contiguous();
  nn::Matrix out(a.state_size, count);
  std::copy_n(y.data_ptr<float>(), out.size(), out.data());
  return out;
}

std::vector<float> MotionTrainer::Parameters() const { return ti::FlatParameters(*state_->module); }

absl::StatusOr<MotionTrainingResult> TrainMotionNet(const MotionTrainerConfig& config,
                                                    const std::string& dataset_path,
                                                    const std::string& out_dir, bool resume,
                                                    std::ostream* progress) {
  const auto start = std::chrono::steady_clock::now();
  SAMP_RETURN_IF_ERROR(config.Validate());
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<const model::MotionDatasetReader> dataset,
                        model::MotionDatasetReader::Open(dataset_path));
  if (progress != nullptr) {
    *progress << absl::StrFormat("motionnet: loading %d training and %d test frames of %s\n",
                                 dataset->FrameCount(model::Split::kTrain),
                                 dataset->FrameCount(model::Split::kTest), dataset_path);
  }
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<MotionTrainer> trainer,
                        MotionTrainer::Create(config, *dataset));
  return ti::RunEpochs<MotionTrainingResult>(
      "motionnet", trainer.get(), config.epochs, out_dir, "motionnet.safetensors", resume, progress,
      [&](const std::string& csv) -> absl::Status {
        SAMP_RETURN_IF_ERROR(ti::WriteTextAtomically(csv, [&](std::ostream& out) {
          out << "epoch,train_recon,train_kl,test_recon,test_joint_cm,sampling_probability,"
                 "learning_rate,seconds\n";
          for (const MotionEpochLosses& l : trainer->history()) {
            out << absl::StrFormat("%d,%.8g,%.8g,%.8g,%.4f,%.4f,%.6g,%.3f\n", l.epoch,
                                   l.train_recon, l.train_kl, l.test_recon, l.test_joint_cm,
                                   l.sampling_probability, l.learning_rate, l.seconds);
          }
        }));
        return WriteLossPlot(csv, out_dir + "/losses.png", MotionNetLossPlot());
      },
      start);
}

}  // namespace samp::training
