// GoalNet's run-time figures on the held-out objects (method.md, "The
// paper's results"), measured with the engine's network (model::GoalNet),
// i.e. exactly what the service runs, not with libtorch.
//
// For every test-split sample its grid gets `samples` goals from the prior
// (GoalNet::SampleGoals, z ~ N(0, sigma^2 I), one SeededRandom(seed) drawn
// in file order), compared with the sample's ground-truth goal:
// - best of N: the drawn goal nearest in position to the truth; its position
//   distance and the angle between its forward and the true forward (the
//   usual protocol for a stochastic predictor, which cannot know which of
//   the valid goals the data recorded);
// - mean over the N: the same two errors averaged over all drawn goals;
// - APD (average pairwise distance): over the N drawn goals, the mean
//   position distance and mean forward angle of every pair, averaged over
//   the object's samples and then over the objects (each object weighs the
//   same);
// - the ground truth's APD: the same pairs over all ground-truth goals of
//   each held-out object, averaged over the objects (the paper's "GT").
// Positions are in the object-centre frame (m, reported in cm); forwards are
// normalised before the angle, which is atan2(|a x b|, a . b) (a zero
// forward gives 0).
//
// Threads: a plain function; the reader and the network are only read.
// Errors: InvalidArgument naming the field (samples, sigma); FailedPrecondition
// for a dataset without test samples or a network whose sizes are not the
// layout's; the reader's errors for a damaged file.
#ifndef SAMP_TRAINING_GOAL_EVAL_H_
#define SAMP_TRAINING_GOAL_EVAL_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "core/model/dataset.h"
#include "core/model/goal_net.h"
#include "core/model/latent.h"

namespace samp::training {

struct GoalEvalConfig {
  int samples = 10;  // [Limit: 2..GoalNetLimits::kMaxGoals] goals drawn per test sample
  uint64_t seed = 1;
  float sigma = model::kGoalNetLatentSigma;  // [Limit: 0..kMaxLatentSigma] (latent.h)
};

struct GoalEvalReport {
  int samples = 0;     // N, as configured
  int objects = 0;     // held-out objects with at least one sample
  uint64_t goals = 0;  // test samples (ground-truth goals)
  double best_position_cm = 0, best_angle_deg = 0;
  double mean_position_cm = 0, mean_angle_deg = 0;
  double apd_position_cm = 0, apd_angle_deg = 0;        // over the N drawn goals
  double gt_apd_position_cm = 0, gt_apd_angle_deg = 0;  // over each object's true goals
};

absl::StatusOr<GoalEvalReport> EvaluateGoalNet(const model::GoalNet& net,
                                               const model::GoalDatasetReader& dataset,
                                               const GoalEvalConfig& config);

// The report as a Markdown table, the paper's figures beside ours.
std::string FormatGoalEvalReport(const GoalEvalReport& report);

}  // namespace samp::training

#endif  // SAMP_TRAINING_GOAL_EVAL_H_
