#include "training/motion_eval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/types/span.h"
#include "core/base/seeded_random.h"
#include "core/clip/clip.h"
#include "core/model/feature_layout.h"
#include "core/model/task_runner.h"
#include "core/skeleton/skeleton.h"
#include "training/rollout_feedback.h"

namespace samp::training {
namespace {

using model::FeatureLayout;
using model::MotionDatasetReader;
using model::MotionFrame;

constexpr int kPoseSize = FeatureLayout::kPose.size();
constexpr int kRootX = FeatureLayout::kTrajectory.At(FeatureLayout::kCurrentSample,
                                                     FeatureLayout::kTrajectoryPosition);
constexpr int kMaxStarts = 10000;
constexpr int kMaxRollouts = 256;
constexpr double kMaxRolloutSeconds = 3600;
constexpr int kMaxThreads = 64;
// Columns per Evaluate: enough for the packed kernel to run matrix-matrix,
// few enough that the batch's inputs stay in cache-friendly megabytes.
constexpr int kRolloutColumns = 1024;
constexpr int kReconColumns = 256;

// Y's trajectory sample 6 is the next root in the current one: one frame's
// step, so its length times the frame rate is the root speed.
double RootSpeed(const float* y) {
  return std::hypot(static_cast<double>(y[kRootX]), static_cast<double>(y[kRootX + 1])) *
         FeatureLayout::kFrameRate;
}

Eigen::Vector3d JointPosition(const float* features, int joint) {
  const float* p = features + FeatureLayout::kPose.At(joint, FeatureLayout::kPosePosition);
  return Eigen::Vector3d(p[0], p[1], p[2]);
}

// Bone b is joint b + 1 to its parent (the pelvis has no bone).
using BoneLengths = std::array<double, skeleton::kJointCount - 1>;
BoneLengths BoneLengthsOf(const float* features) {
  BoneLengths lengths;
  for (int j = 1; j < skeleton::kJointCount; ++j) {
    const int parent = skeleton::Parent(skeleton::JointAt(j));
    lengths[j - 1] = (JointPosition(features, j) - JointPosition(features, parent)).norm();
  }
  return lengths;
}

int DominantAction(const float* x) {
  const float* actions = x + FeatureLayout::kTrajectory.At(FeatureLayout::kCurrentSample,
                                                           FeatureLayout::kTrajectoryActions);
  return static_cast<int>(std::max_element(actions, actions + FeatureLayout::kActions) - actions);
}

bool AllFinite(const float* values, int size) {
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

struct TestFrame {
  uint64_t index = 0;  // in the file
  uint32_t sequence = 0;
};

std::vector<TestFrame> TestFrames(const MotionDatasetReader& dataset) {
  std::vector<TestFrame> frames;
  const std::vector<model::MotionSequence>& sequences = dataset.sequences();
  for (size_t s = 0; s < sequences.size(); ++s) {
    if (sequences[s].split != model::Split::kTest) continue;
    for (uint64_t f = 0; f < sequences[s].frame_count; ++f) {
      frames.push_back({sequences[s].first_frame + f, static_cast<uint32_t>(s)});
    }
  }
  return frames;
}

// `count` of `frames` evenly spaced, all of them when count is 0 or >= size.
std::vector<TestFrame> Pick(const std::vector<TestFrame>& frames, uint64_t count) {
  const uint64_t n = frames.size();
  if (count == 0 || count >= n) return frames;
  std::vector<TestFrame> picked(count);
  for (uint64_t i = 0; i < count; ++i) picked[i] = frames[i * n / count];
  return picked;
}

// Calls body(begin, end) over [0, n) in runner->parallelism() contiguous
// parts (on the calling thread without a runner); the parts do not overlap,
// so bodies that write per-index results need no locking.
void ParallelFor(model::TaskRunner* runner, int n,
                 const std::function<void(int begin, int end)>& body) {
  const int tasks = runner == nullptr ? 1 : std::min(runner->parallelism(), std::max(n, 1));
  if (tasks <= 1) {
    body(0, n);
    return;
  }
  runner->Run(tasks, [&](int task) {
    body(static_cast<int>(int64_t{n} * task / tasks),
         static_cast<int>(int64_t{n} * (task + 1) / tasks));
  });
}

// What a rollout's pose features are measured against: the training split's
// per-feature range of Y's pose block and its largest root speed.
struct DataRange {
  std::array<float, kPoseSize> low, high;
  double max_root_speed = 0;
};

absl::StatusOr<DataRange> ScanTraining(const MotionDatasetReader& dataset,
                                       model::TaskRunner* runner, std::ostream* progress) {
  std::vector<uint64_t> frames;
  for (const model::MotionSequence& sequence : dataset.sequences()) {
    if (sequence.split != model::Split::kTrain) continue;
    for (uint64_t f = 0; f < sequence.frame_count; ++f) frames.push_back(sequence.first_frame + f);
  }
  const int tasks = runner == nullptr ? 1 : runner->parallelism();
  std::vector<DataRange> parts(tasks);
  std::vector<absl::Status> statuses(tasks);
  const uint64_t n = frames.size();
  auto scan = [&](int task) {
    DataRange& range = parts[task];
    range.low.fill(std::numeric_limits<float>::infinity());
    range.high.fill(-std::numeric_limits<float>::infinity());
    MotionFrame frame;
    const uint64_t begin = n * task / tasks, end = n * (task + 1) / tasks;
    for (uint64_t k = begin; k < end; ++k) {
      if (absl::Status status = dataset.ReadFrame(frames[k], &frame); !status.ok()) {
        statuses[task] = status;
        return;
      }
      for (int i = 0; i < kPoseSize; ++i) {
        range.low[i] = std::min(range.low[i], frame.y[i]);
        range.high[i] = std::max(range.high[i], frame.y[i]);
      }
      range.max_root_speed = std::max(range.max_root_speed, RootSpeed(frame.y.data()));
      // Task 0's share stands for the whole scan's progress.
      if (task == 0 && progress != nullptr && (k - begin) % 2000 == 0) {
        *progress << absl::StrFormat("\rtraining range: %.0f%%   ",
                                     100.0 * (k - begin) / std::max<uint64_t>(end - begin, 1))
                  << std::flush;
      }
    }
  };
  if (tasks == 1) {
    scan(0);
  } else {
    runner->Run(tasks, scan);
  }
  for (const absl::Status& status : statuses) {
    if (!status.ok()) return status;
  }
  DataRange range = parts[0];
  for (int t = 1; t < tasks; ++t) {
    for (int i = 0; i < kPoseSize; ++i) {
      range.low[i] = std::min(range.low[i], parts[t].low[i]);
      range.high[i] = std::max(range.high[i], parts[t].high[i]);
    }
    range.max_root_speed = std::max(range.max_root_speed, parts[t].max_root_speed);
  }
  if (progress != nullptr) *progress << "\rtraining range: done   \n" << std::flush;
  return range;
}

absl::Status Reconstruct(const model::MotionNet& net, const MotionDatasetReader& dataset,
                         const std::vector<TestFrame>& frames, model::TaskRunner* runner,
                         std::ostream* progress, MotionEvalReport* report) {
  const std::vector<float>& stddev = dataset.stats().y.stddev;
  const int latent = net.architecture().latent_size;
  model::MotionNetScratch scratch;
  nn::Matrix x, interaction, y_truth, y;
  std::vector<MotionFrame> batch(kReconColumns);
  std::vector<absl::Status> statuses(kReconColumns);
  double recon = 0, joint_cm = 0, root_cm = 0;
  for (size_t first = 0; first < frames.size(); first += kReconColumns) {
    if (progress != nullptr) {
      *progress << absl::StrFormat("\rreconstruction: frame %d/%d   ", first, frames.size())
                << std::flush;
    }
    const int columns = static_cast<int>(std::min<size_t>(kReconColumns, frames.size() - first));
    ParallelFor(runner, columns, [&](int begin, int end) {
      for (int c = begin; c < end; ++c) {
        statuses[c] = dataset.ReadFrame(frames[first + c].index, &batch[c]);
      }
    });
    for (int c = 0; c < columns; ++c) {
      if (!statuses[c].ok()) return statuses[c];
    }
    x.resize(FeatureLayout::kMotionSize, columns);
    interaction.resize(FeatureLayout::kInteractionSize, columns);
    y_truth.resize(FeatureLayout::kMotionSize, columns);
    for (int c = 0; c < columns; ++c) {
      x.col(c) = Eigen::Map<const nn::Vector>(batch[c].x.data(), FeatureLayout::kMotionSize);
      interaction.col(c) = Eigen::Map<const nn::Vector>(batch[c].interaction.data(),
                                                        FeatureLayout::kInteractionSize);
      y_truth.col(c) = Eigen::Map<const nn::Vector>(batch[c].y.data(), FeatureLayout::kMotionSize);
    }
    const nn::Matrix z = nn::Matrix::Zero(latent, columns);
    if (absl::Status status = net.Evaluate(x, interaction, z, &scratch, &y, runner); !status.ok()) {
      return status;
    }
    for (int c = 0; c < columns; ++c) {
      const float* predicted = y.col(c).data();
      const float* truth = y_truth.col(c).data();
      double squares = 0;
      for (int i = 0; i < FeatureLayout::kMotionSize; ++i) {
        const double error = (static_cast<double>(predicted[i]) - truth[i]) / stddev[i];
        squares += error * error;
      }
      recon += squares;
      for (int j = 0; j < FeatureLayout::kJoints; ++j) {
        joint_cm += 100 * (JointPosition(predicted, j) - JointPosition(truth, j)).norm();
      }
      root_cm += 100 * std::hypot(static_cast<double>(predicted[kRootX]) - truth[kRootX],
                                  static_cast<double>(predicted[kRootX + 1]) - truth[kRootX + 1]);
    }
  }
  const double n = static_cast<double>(frames.size());
  report->test_frames = frames.size();
  report->recon = recon / n;
  report->joint_cm = joint_cm / (n * FeatureLayout::kJoints);
  report->root_cm = root_cm / n;
  if (progress != nullptr) *progress << "\rreconstruction: done" << std::string(20, ' ') << "\n";
  return absl::OkStatus();
}

uint64_t RolloutSeed(uint64_t seed, int start, int rollout) {
  base::SeededRandom mix(seed);
  const uint64_t salt = mix.NextBits();
  base::SeededRandom column(salt ^ ((static_cast<uint64_t>(start) << 8) | rollout));
  return column.NextBits();
}

// One start's place in its clip while its rollouts go on.
struct StartState {
  const model::MotionSequence* sequence = nullptr;
  uint64_t index = 0;  // the truth's current frame in the file
  bool holds = false;  // the clip is over: the truth stays at its last frame
  MotionFrame truth, next;
  BoneLengths bones;  // of the start frame
  int action = 0;     // the start frame's dominant action
  double apd_sum = 0;
  int apd_frames = 0;
};

// Everything the stability and diversity figures sum over the starts.
struct RolloutTotals {
  double max_bone_drift_cm = 0;
  double max_root_speed = 0;
  uint64_t out_of_range = 0;
  bool all_finite = true;
  std::array<double, clip::kActionCount> apd_sum = {};
  std::array<int, clip::kActionCount> apd_starts = {};
};

// Rolls out `starts` (global indices first .. first + starts.size() - 1)
// with `rollouts` columns each.
absl::Status RollOut(const model::MotionNet& net, const MotionDatasetReader& dataset,
                     const std::vector<TestFrame>& starts, int first, int total_starts,
                     const MotionEvalConfig& config, const DataRange& range, int frames,
                     int apd_frames, model::TaskRunner* runner, RolloutTotals* totals) {
  const int rollouts = config.rollouts;
  const int count = static_cast<int>(starts.size());
  const int columns = count * rollouts;
  const std::vector<float>& stddev = dataset.stats().y.stddev;
  std::vector<StartState> state(count);
  nn::Matrix x(FeatureLayout::kMotionSize, columns);
  nn::Matrix interaction(FeatureLayout::kInteractionSize, columns);
  nn::Matrix z, y;
  for (int s = 0; s < count; ++s) {
    StartState& start = state[s];
    start.sequence = &dataset.sequences()[starts[s].sequence];
    start.index = starts[s].index;
    if (absl::Status status = dataset.ReadFrame(start.index, &start.truth); !status.ok()) {
      return status;
    }
    start.bones = BoneLengthsOf(start.truth.x.data());
    start.action = DominantAction(start.truth.x.data());
    for (int r = 0; r < rollouts; ++r) {
      x.col(s * rollouts + r) =
          Eigen::Map<const nn::Vector>(start.truth.x.data(), FeatureLayout::kMotionSize);
      interaction.col(s * rollouts + r) = Eigen::Map<const nn::Vector>(
          start.truth.interaction.data(), FeatureLayout::kInteractionSize);
    }
  }
  std::vector<RolloutTracker> trackers(columns);
  std::vector<char> alive(columns, 1);
  std::vector<base::SeededRandom> randoms;
  randoms.reserve(columns);
  for (int s = 0; s < count; ++s) {
    for (int r = 0; r < rollouts; ++r) randoms.emplace_back(RolloutSeed(config.seed, first + s, r));
  }
  std::vector<base::SeededRandom*> sources(columns);
  for (int c = 0; c < columns; ++c) sources[c] = &randoms[c];
  std::vector<absl::Status> statuses(count);
  model::MotionNetScratch scratch;

  for (int t = 0; t < frames; ++t) {
    if (config.progress != nullptr && t % 30 == 0) {
      *config.progress << absl::StrFormat("\rrollouts: starts %d-%d of %d, second %d/%d   ",
                                          first + 1, first + count, total_starts,
                                          t / FeatureLayout::kFrameRate,
                                          frames / FeatureLayout::kFrameRate)
                       << std::flush;
    }
    model::DrawLatentBatch(config.sigma, net.architecture().latent_size, sources, &z);
    if (absl::Status status = net.Evaluate(x, interaction, z, &scratch, &y, runner); !status.ok()) {
      return status;
    }
    for (int c = 0; c < columns; ++c) {
      if (!alive[c]) continue;
      const float* predicted = y.col(c).data();
      if (!AllFinite(predicted, FeatureLayout::kMotionSize)) {
        alive[c] = 0;
        totals->all_finite = false;
        totals->out_of_range += frames - t;
        continue;
      }
      const BoneLengths bones = BoneLengthsOf(predicted);
      const BoneLengths& at_start = state[c / rollouts].bones;
      for (size_t b = 0; b < bones.size(); ++b) {
        totals->max_bone_drift_cm =
            std::max(totals->max_bone_drift_cm, 100 * std::abs(bones[b] - at_start[b]));
      }
      totals->max_root_speed = std::max(totals->max_root_speed, RootSpeed(predicted));
      for (int i = 0; i < kPoseSize; ++i) {
        if (predicted[i] < range.low[i] - stddev[i] || predicted[i] > range.high[i] + stddev[i]) {
          ++totals->out_of_range;
          break;
        }
      }
    }
    if (t < apd_frames) {
      for (int s = 0; s < count; ++s) {
        double distances = 0;
        int pairs = 0;
        for (int a = s * rollouts; a < (s + 1) * rollouts; ++a) {
          for (int b = a + 1; b < (s + 1) * rollouts; ++b) {
            if (!alive[a] || !alive[b]) continue;
            distances +=
                (y.col(a).head(kPoseSize) - y.col(b).head(kPoseSize)).cast<double>().norm();
            ++pairs;
          }
        }
        if (pairs == 0) continue;
        state[s].apd_sum += distances / pairs;
        ++state[s].apd_frames;
      }
    }
    if (t + 1 == frames) break;

    // The truth's next frame, then every rollout's next input from its own
    // prediction, in parallel over the starts (each writes its own columns).
    ParallelFor(runner, count, [&](int begin, int end) {
      for (int s = begin; s < end; ++s) {
        StartState& start = state[s];
        const uint64_t last = start.sequence->first_frame + start.sequence->frame_count - 1;
        if (!start.holds && start.index == last) start.holds = true;
        if (!start.holds) {
          statuses[s] = dataset.ReadFrame(start.index + 1, &start.next);
          if (!statuses[s].ok()) return;
        }
        const MotionFrame& i_source = start.holds ? start.truth : start.next;
        for (int c = s * rollouts; c < (s + 1) * rollouts; ++c) {
          if (!alive[c]) continue;
          trackers[c].FeedBack(
              absl::MakeConstSpan(y.col(c).data(), FeatureLayout::kMotionSize), start.truth.y,
              i_source.interaction, start.holds,
              absl::MakeSpan(x.col(c).data(), FeatureLayout::kMotionSize),
              absl::MakeSpan(interaction.col(c).data(), FeatureLayout::kInteractionSize));
        }
        if (!start.holds) {
          std::swap(start.truth, start.next);
          ++start.index;
        }
      }
    });
    for (const absl::Status& status : statuses) {
      if (!status.ok()) return status;
    }
  }
  for (const StartState& start : state) {
    if (start.apd_frames == 0) continue;
    totals->apd_sum[start.action] += start.apd_sum / start.apd_frames;
    ++totals->apd_starts[start.action];
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status MotionEvalConfig::Validate() const {
  if (max_test_frames < 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("MotionEvalConfig.max_test_frames: must be >= 0, got %d", max_test_frames));
  }
  if (starts < 1 || starts > kMaxStarts) {
    return absl::InvalidArgumentError(
        absl::StrFormat("MotionEvalConfig.starts: must be in [1, %d], got %d", kMaxStarts, starts));
  }
  if (rollouts < 2 || rollouts > kMaxRollouts) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "MotionEvalConfig.rollouts: must be in [2, %d], got %d", kMaxRollouts, rollouts));
  }
  if (!(rollout_seconds > 0 && rollout_seconds <= kMaxRolloutSeconds)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("MotionEvalConfig.rollout_seconds: must be in (0, %g], got %g",
                        kMaxRolloutSeconds, rollout_seconds));
  }
  if (!(apd_seconds > 0 && apd_seconds <= rollout_seconds)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "MotionEvalConfig.apd_seconds: must be in (0, rollout_seconds = %g], got %g",
        rollout_seconds, apd_seconds));
  }
  if (absl::Status status = model::ValidateLatentSigma(sigma, "MotionEvalConfig.sigma");
      !status.ok()) {
    return status;
  }
  if (threads < 1 || threads > kMaxThreads) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "MotionEvalConfig.threads: must be in [1, %d], got %d", kMaxThreads, threads));
  }
  return absl::OkStatus();
}

absl::StatusOr<MotionEvalReport> EvaluateMotionNet(const model::MotionNet& net,
                                                   const model::MotionDatasetReader& dataset,
                                                   const MotionEvalConfig& config) {
  if (absl::Status status = config.Validate(); !status.ok()) return status;
  const model::MotionNetArchitecture& architecture = net.architecture();
  if (architecture.state_size != FeatureLayout::kMotionSize ||
      architecture.interaction_size != FeatureLayout::kInteractionSize) {
    return absl::FailedPreconditionError(
        absl::StrFormat("MotionNet: state/interaction sizes %d/%d are not the layout's %d/%d",
                        architecture.state_size, architecture.interaction_size,
                        FeatureLayout::kMotionSize, FeatureLayout::kInteractionSize));
  }
  const std::vector<TestFrame> test = TestFrames(dataset);
  if (test.empty()) return absl::FailedPreconditionError("MotionNet dataset: no test-split frames");
  if (dataset.FrameCount(model::Split::kTrain) == 0) {
    return absl::FailedPreconditionError("MotionNet dataset: no training-split frames");
  }
  std::unique_ptr<model::ThreadTeam> team;
  if (config.threads > 1) team = std::make_unique<model::ThreadTeam>(config.threads);
  model::TaskRunner* runner = team.get();

  MotionEvalReport report;
  if (absl::Status status =
          Reconstruct(net, dataset, Pick(test, static_cast<uint64_t>(config.max_test_frames)),
                      runner, config.progress, &report);
      !status.ok()) {
    return status;
  }
  absl::StatusOr<DataRange> range = ScanTraining(dataset, runner, config.progress);
  if (!range.ok()) return range.status();
  report.data_max_root_speed = range->max_root_speed;

  const std::vector<TestFrame> starts = Pick(test, static_cast<uint64_t>(config.starts));
  const int frames = std::max(
      1, static_cast<int>(std::lround(config.rollout_seconds * FeatureLayout::kFrameRate)));
  const int apd_frames = std::clamp(
      static_cast<int>(std::lround(config.apd_seconds * FeatureLayout::kFrameRate)), 1, frames);
  const int total = static_cast<int>(starts.size());
  const int per_batch = std::max(1, kRolloutColumns / config.rollouts);
  RolloutTotals totals;
  for (int first = 0; first < total; first += per_batch) {
    const std::vector<TestFrame> chunk(starts.begin() + first,
                                       starts.begin() + std::min(total, first + per_batch));
    if (absl::Status status = RollOut(net, dataset, chunk, first, total, config, *range, frames,
                                      apd_frames, runner, &totals);
        !status.ok()) {
      return status;
    }
  }
  if (config.progress != nullptr)
    *config.progress << "\rrollouts: done" << std::string(40, ' ') << "\n";

  report.starts = total;
  report.rollouts = config.rollouts;
  report.rollout_seconds = static_cast<double>(frames) / FeatureLayout::kFrameRate;
  report.apd_seconds = static_cast<double>(apd_frames) / FeatureLayout::kFrameRate;
  report.sigma = config.sigma;
  report.max_bone_drift_cm = totals.max_bone_drift_cm;
  report.max_root_speed = totals.max_root_speed;
  report.out_of_range_share = static_cast<double>(totals.out_of_range) /
                              (static_cast<double>(total) * config.rollouts * frames);
  report.all_finite = totals.all_finite;
  for (int a = 0; a < clip::kActionCount; ++a) {
    report.apd_starts[a] = totals.apd_starts[a];
    report.apd[a] = totals.apd_starts[a] == 0 ? std::numeric_limits<double>::quiet_NaN()
                                              : totals.apd_sum[a] / totals.apd_starts[a];
  }
  return report;
}

std::string FormatMotionEvalReport(const MotionEvalReport& r) {
  std::string out = absl::StrFormat(
      "MotionNet on the held-out objects: %d test frames teacher-forced (z = 0); %d starts x %d "
      "rollouts of %.1f s (sigma %.2f)\n\n",
      r.test_frames, r.starts, r.rollouts, r.rollout_seconds, r.sigma);
  absl::StrAppend(&out, "| reconstruction | ours |\n|---|---|\n");
  absl::StrAppendFormat(&out, "| loss per frame (sum over 647 normalised features) | %.4f |\n",
                        r.recon);
  absl::StrAppendFormat(&out, "| joint position error (pose block) | %.2f cm |\n", r.joint_cm);
  absl::StrAppendFormat(&out, "| next root position error | %.2f cm |\n\n", r.root_cm);

  absl::StrAppend(&out, "| stability | ours | data |\n|---|---|---|\n");
  absl::StrAppendFormat(&out, "| largest bone-length drift from the start frame | %.2f cm | - |\n",
                        r.max_bone_drift_cm);
  absl::StrAppendFormat(&out, "| largest root speed | %.2f m/s | %.2f m/s (training Y) |\n",
                        r.max_root_speed, r.data_max_root_speed);
  absl::StrAppendFormat(&out,
                        "| frames with a pose feature outside the training range +- 1 std | "
                        "%.2f%% | - |\n",
                        100 * r.out_of_range_share);
  absl::StrAppendFormat(&out, "| every value finite | %s | - |\n\n", r.all_finite ? "yes" : "no");

  // method.md: SAMP's APD and the ground truth's (no figure for idle).
  static constexpr std::array<const char*, clip::kActionCount> kNames = {"idle", "walk", "run",
                                                                         "sit", "lie down"};
  static constexpr std::array<const char*, clip::kActionCount> kPaper = {
      "-", "5.63 (GT 5.95)", "5.75 (GT 7.74)", "5.05 (GT 5.18)", "6.69 (GT 7.52)"};
  absl::StrAppendFormat(&out,
                        "| diversity APD, %d rollouts, first %.1f s, by the start's action | ours "
                        "| starts | paper |\n|---|---|---|---|\n",
                        r.rollouts, r.apd_seconds);
  for (int a = 0; a < clip::kActionCount; ++a) {
    const std::string ours = r.apd_starts[a] == 0 ? "-" : absl::StrFormat("%.2f", r.apd[a]);
    absl::StrAppendFormat(&out, "| %s | %s | %d | %s |\n", kNames[a], ours, r.apd_starts[a],
                          kPaper[a]);
  }
  return out;
}

}  // namespace samp::training
