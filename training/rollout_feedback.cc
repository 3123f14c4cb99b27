#include "training/rollout_feedback.h"

#include <array>

#include "core/model/feature_layout.h"
#include "core/model/motion_state.h"

namespace samp::training {

using geometry::Rigid;
using model::FeatureLayout;

void RolloutTracker::FeedBack(absl::Span<const float> y_predicted, absl::Span<const float> y_truth,
                              absl::Span<const float> i_next, bool truth_holds,
                              absl::Span<float> x_next, absl::Span<float> i_next_out) {
  // The truth's Y_t moved from R_t to P_t, so that ReexpressPrediction sees
  // both vectors relative to the same current root (R_t's frame is the
  // common parent here).
  std::array<float, FeatureLayout::kMotionSize> truth_here;
  model::ChangeReferenceRoot(y_truth, Rigid::Identity(), offset_, absl::MakeSpan(truth_here));
  model::ReexpressPrediction(y_predicted, truth_here, x_next);
  const Rigid predicted_step = model::TrajectoryRoot(y_predicted, FeatureLayout::kCurrentSample);
  const Rigid true_step = truth_holds
                              ? Rigid::Identity()
                              : model::TrajectoryRoot(y_truth, FeatureLayout::kCurrentSample);
  offset_ = true_step.inverse(Eigen::Isometry) * offset_ * predicted_step;
  // I_{t+1} is relative to R_{t+1}, whose frame is now the common parent.
  model::ReexpressInteraction(i_next, Rigid::Identity(), offset_, i_next_out);
  on_truth_ = false;
}

}  // namespace samp::training
