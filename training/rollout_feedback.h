// One autoregressive rollout followed against the recorded clip it starts
// from: what scheduled sampling in the trainer and the rollouts of the
// MotionNet evaluation both need (method.md, "Training"). When a prediction
// is fed back, the next input is built by core/model's ReexpressPrediction,
// the same code the run-time controller uses, with the goal block reset to
// the clip's truth.
//
// Frames. The clip's frame t has its root R_t (the dataset's X_t and Y_t are
// relative to it, I_t's cell centres too). A rollout that has been fed its
// own predictions stands at a root P_t of its own. The tracker keeps
// `offset` = P_t expressed in R_t's frame (identity while the rollout is on
// the truth), which is all it needs: the dataset stores no world roots.
// Step t -> t+1 with the prediction Y'_t (relative to P_t):
//   the truth moved to R_{t+1} = R_t * TrajectoryRoot(Y_t, 6),
//   the rollout to        P_{t+1} = P_t * TrajectoryRoot(Y'_t, 6),
//   so offset_{t+1} = TrajectoryRoot(Y_t, 6)^-1 * offset_t * TrajectoryRoot(Y'_t, 6).
// With `truth_holds` the clip is over and the truth stays where it ended
// (R_{t+1} = R_t, its last Y and I reused): the goal stays fixed in the
// world while the rollout goes on.
//
// All vectors are raw (not normalised) features in the layout of
// core/model/feature_layout.h: Y and X 647 floats, I 2048.
// Thread safety: a value type. Spans of the wrong size abort (core/model's
// Encode/Decode contract).
#ifndef SAMP_TRAINING_ROLLOUT_FEEDBACK_H_
#define SAMP_TRAINING_ROLLOUT_FEEDBACK_H_

#include "absl/types/span.h"
#include "core/geometry/geometry.h"

namespace samp::training {

class RolloutTracker {
 public:
  // True until the first FeedBack and after TakeTruth: the rollout is on
  // the clip's truth and its next input is the dataset's own X and I.
  bool on_truth() const { return on_truth_; }
  // P_t in R_t's frame.
  const geometry::Rigid& offset() const { return offset_; }

  // The prediction `y_predicted` (relative to P_t) fed back: writes the
  // next input X'_{t+1} (relative to P_{t+1}, goal block from the truth)
  // and I'_{t+1} (the clip's `i_next`, given relative to R_{t+1}, moved to
  // P_{t+1}). `y_truth` is the clip's Y_t (relative to R_t). With
  // `truth_holds`, R_{t+1} = R_t and `i_next` is relative to R_t. The
  // outputs may not alias the inputs.
  void FeedBack(absl::Span<const float> y_predicted, absl::Span<const float> y_truth,
                absl::Span<const float> i_next, bool truth_holds, absl::Span<float> x_next,
                absl::Span<float> i_next_out);

  // The clip's X_{t+1} and I_{t+1} are the next input: the rollout jumps
  // back onto the truth.
  void TakeTruth() {
    offset_ = geometry::Rigid::Identity();
    on_truth_ = true;
  }

 private:
  geometry::Rigid offset_ = geometry::Rigid::Identity();
  bool on_truth_ = true;
};

}  // namespace samp::training

#endif  // SAMP_TRAINING_ROLLOUT_FEEDBACK_H_
