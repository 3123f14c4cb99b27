// MotionNet's figures on the held-out objects (issue 6; method.md, "The
// paper's results"), measured with the engine's network (model::MotionNet),
// i.e. exactly what the service runs, not with libtorch.
//
// 1. Reconstruction: every test-split frame (or `max_test_frames` of them,
//    evenly spaced) evaluated teacher-forced (X and I from the clip) with
//    z = 0, against the dataset's Y: the per-frame sum of squared errors in
//    normalised units (the trainer's loss without KL), the mean joint position
//    error of the pose block (cm) and of the new root (trajectory sample 6, cm).
// 2. Stability: from `starts` test frames (evenly spread over the test
//    sequences' frames), autoregressive rollouts of `rollout_seconds`, each
//    frame's prediction fed back by training/rollout_feedback.h (goal block
//    from the clip; once the clip is over the truth holds at its last frame,
//    so the goal stays fixed in the world), z ~ N(0, sigma^2) per frame from
//    SeededRandom. Reported: the largest drift of any bone length in the
//    predicted pose block from that bone's length in the start frame (cm;
//    the runtime re-imposes bone lengths, so this is what it has to absorb),
//    the largest root speed (m/s, from trajectory sample 6 of Y, times 30)
//    beside the largest in the training split's Y, the share of rollout
//    frames with any pose feature outside the training split's range by more
//    than one standard deviation (the dataset's, which is 1 for a feature
//    that is constant in the data), and whether any value was not finite.
//    The training split's figures come from one pass over its frames. A
//    rollout that produces a value that is not finite stops there: its
//    remaining frames count as out of range and leave the maxima and the
//    APD (which then averages over the pairs of rollouts still going).
// 3. Diversity: `rollouts` rollouts from the same start (different latent
//    draws), the APD over the pose block's raw features (positions,
//    forward/up axes, velocities: the paper's {j_p, j_r, j_v}):
//    per frame, the mean L2 distance over all pairs of rollouts, averaged
//    over the first `apd_seconds` of the rollouts and then over the starts
//    whose start frame's dominant action is that action (walk, sit, lie;
//    paper: 5.63 / 5.05 / 6.69).
//
// Frame picks: k of N frames are frames floor(i * N / k), i = 0 .. k-1, of
// the test sequences' frames in file order (all of them when k >= N; starts
// are then N). The recon loss is normalised with the dataset's training
// statistics (what the trainer uses); the dominant action of a start is the
// largest of its X's current trajectory-sample actions (the first on a tie).
//
// Threads: a plain function over read-only inputs; batches its rollouts
// (all starts together, up to a batch bound) through MotionNet::Evaluate,
// one column per rollout, each with its own SeededRandom seeded from
// (seed, start, rollout), so the figures do not depend on the batching or
// on `threads`.
// Errors: InvalidArgument naming the config field; FailedPrecondition for a
// dataset without test frames or without training frames (the ranges and
// the statistics come from those), or a network whose sizes are not the layout's;
// the reader's errors for a damaged file.
#ifndef SAMP_TRAINING_MOTION_EVAL_H_
#define SAMP_TRAINING_MOTION_EVAL_H_

#include <array>
#include <cstdint>
#include <ostream>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/model/dataset.h"
#include "core/model/latent.h"
#include "core/model/motion_net.h"

namespace samp::training {

struct MotionEvalConfig {
  int max_test_frames = 0;      // [Limit: >= 0] 0: all test frames
  int starts = 20;              // [Limit: 1..10000] rollout starts
  int rollouts = 10;            // [Limit: 2..256] per start
  double rollout_seconds = 60;  // [Limit: (0, 3600]]
  double apd_seconds = 10;      // [Limit: (0, rollout_seconds]]
  uint64_t seed = 1;
  float sigma = model::kMotionNetLatentSigma;  // [Limit: 0..kMaxLatentSigma]
  // Evaluate's threads (model::ThreadTeam); results do not depend on it.
  int threads = 1;  // [Limit: 1..64]
  // Where "\r"-updated progress lines go (reconstruction, the training scan,
  // the rollouts); null: nowhere. Not owned.
  std::ostream* progress = nullptr;

  // Every field within its limit. Errors: InvalidArgument naming the field
  // ("MotionEvalConfig.starts: ...").
  absl::Status Validate() const;
};

struct MotionEvalReport {
  // Reconstruction.
  uint64_t test_frames = 0;
  double recon = 0;     // per frame, normalised, z = 0
  double joint_cm = 0;  // mean over frames and joints
  double root_cm = 0;   // mean over frames
  // Stability.
  int starts = 0;  // as used: at most the test frames
  int rollouts = 0;
  double rollout_seconds = 0;  // as used: whole frames
  double apd_seconds = 0;      // as used: whole frames
  float sigma = 0;
  double max_bone_drift_cm = 0;
  double max_root_speed = 0;       // m/s, rollouts
  double data_max_root_speed = 0;  // m/s, training split's Y
  double out_of_range_share = 0;   // of rollout frames
  bool all_finite = true;
  // Diversity, per action (clip::Action order; NaN where no start had it
  // as its dominant action, or none of those starts kept two rollouts
  // finite for a frame).
  std::array<double, 5> apd = {};
  std::array<int, 5> apd_starts = {};
};

absl::StatusOr<MotionEvalReport> EvaluateMotionNet(const model::MotionNet& net,
                                                   const model::MotionDatasetReader& dataset,
                                                   const MotionEvalConfig& config);

// The report as Markdown tables, the paper's figures beside ours ("-" for
// an APD that is NaN).
std::string FormatMotionEvalReport(const MotionEvalReport& report);

}  // namespace samp::training

#endif  // SAMP_TRAINING_MOTION_EVAL_H_
