#include "training/goal_eval.h"

#include <cmath>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/seeded_random.h"
#include "core/model/feature_layout.h"

namespace samp::training {
namespace {

using model::FeatureLayout;
constexpr double kDegrees = 57.29577951308232;
constexpr int kPosition = FeatureLayout::kGoalNetPosition;
constexpr int kForward = FeatureLayout::kGoalNetForward;

// Angle (deg) between two forwards; atan2 stays accurate near 0 and 180
// degrees, where acos of a rounded dot product does not.
double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kDegrees;
}

struct Goal {
  Eigen::Vector3d position;
  Eigen::Vector3d forward;
};

Goal ToGoal(const float* goal) {
  return {Eigen::Vector3d(goal[kPosition], goal[kPosition + 1], goal[kPosition + 2]),
          Eigen::Vector3d(goal[kForward], goal[kForward + 1], goal[kForward + 2])};
}

// Mean position distance (m) and forward angle (deg) over all pairs; false
// with fewer than two goals.
bool PairwiseMeans(const std::vector<Goal>& goals, double* position_m, double* angle_deg) {
  const size_t n = goals.size();
  if (n < 2) return false;
  double distances = 0, angles = 0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      distances += (goals[i].position - goals[j].position).norm();
      angles += AngleDeg(goals[i].forward, goals[j].forward);
    }
  }
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
  *position_m = distances / pairs;
  *angle_deg = angles / pairs;
  return true;
}

}  // namespace

absl::StatusOr<GoalEvalReport> EvaluateGoalNet(const model::GoalNet& net,
                                               const model::GoalDatasetReader& dataset,
                                               const GoalEvalConfig& config) {
  if (config.samples < 2 || config.samples > model::GoalNetLimits::kMaxGoals) {
    return absl::InvalidArgumentError(
        absl::StrFormat("GoalEvalConfig.samples: must be in [2, %d], got %d",
                        model::GoalNetLimits::kMaxGoals, config.samples));
  }
  if (absl::Status status = model::ValidateLatentSigma(config.sigma, "GoalEvalConfig.sigma");
      !status.ok()) {
    return status;
  }
  const model::GoalNetArchitecture& architecture = net.architecture();
  if (architecture.interaction_size != FeatureLayout::kInteractionSize ||
      architecture.goal_size != FeatureLayout::kGoalNetGoalSize) {
    return absl::FailedPreconditionError(
        absl::StrFormat("GoalNet: interaction/goal sizes %d/%d are not the layout's %d/%d",
                        architecture.interaction_size, architecture.goal_size,
                        FeatureLayout::kInteractionSize, FeatureLayout::kGoalNetGoalSize));
  }
  absl::StatusOr<model::GoalDatasetReader::Arrays> test = dataset.Load(model::Split::kTest);
  if (!test.ok()) return test.status();
  if (test->samples == 0) {
    return absl::FailedPreconditionError("GoalNet dataset: no test-split samples");
  }

  const size_t object_count = dataset.objects().size();
  // Per object: its true goals, and the sum and count of its samples' APDs.
  std::vector<std::vector<Goal>> truths(object_count);
  std::vector<double> apd_position(object_count, 0), apd_angle(object_count, 0);
  std::vector<uint64_t> apd_count(object_count, 0);

  GoalEvalReport report;
  report.samples = config.samples;
  report.goals = test->samples;
  base::SeededRandom random(config.seed);
  model::GoalNetScratch scratch;
  nn::Matrix drawn;
  std::vector<Goal> goals(config.samples);
  double best_position = 0, best_angle = 0, mean_position = 0, mean_angle = 0;
  for (uint64_t s = 0; s < test->samples; ++s) {
    const Eigen::Map<const nn::Vector> grid(test->grid.data() + s * FeatureLayout::kInteractionSize,
                                            FeatureLayout::kInteractionSize);
    if (absl::Status status =
            net.SampleGoals(grid, config.samples, &random, &scratch, &drawn, config.sigma);
        !status.ok()) {
      return status;
    }
    const Goal truth = ToGoal(test->goal.data() + s * FeatureLayout::kGoalNetGoalSize);
    double nearest = INFINITY, nearest_angle = 0;
    for (int k = 0; k < config.samples; ++k) {
      goals[k] = ToGoal(drawn.col(k).data());
      const double distance = (goals[k].position - truth.position).norm();
      const double angle = AngleDeg(goals[k].forward, truth.forward);
      mean_position += distance / config.samples;
      mean_angle += angle / config.samples;
      if (distance < nearest) {
        nearest = distance;
        nearest_angle = angle;
      }
    }
    best_position += nearest;
    best_angle += nearest_angle;
    double position = 0, angle = 0;
    PairwiseMeans(goals, &position, &angle);
    const uint32_t object = test->object[s];
    apd_position[object] += position;
    apd_angle[object] += angle;
    ++apd_count[object];
    truths[object].push_back(truth);
  }
  const double n = static_cast<double>(test->samples);
  report.best_position_cm = 100 * best_position / n;
  report.best_angle_deg = best_angle / n;
  report.mean_position_cm = 100 * mean_position / n;
  report.mean_angle_deg = mean_angle / n;

  int gt_objects = 0;
  for (size_t o = 0; o < object_count; ++o) {
    if (apd_count[o] == 0) continue;
    ++report.objects;
    report.apd_position_cm += 100 * apd_position[o] / apd_count[o];
    report.apd_angle_deg += apd_angle[o] / apd_count[o];
    double position = 0, angle = 0;
    // An object with a single goal has no pair and no ground-truth spread.
    if (PairwiseMeans(truths[o], &position, &angle)) {
      ++gt_objects;
      report.gt_apd_position_cm += 100 * position;
      report.gt_apd_angle_deg += angle;
    }
  }
  report.apd_position_cm /= report.objects;
  report.apd_angle_deg /= report.objects;
  if (gt_objects > 0) {
    report.gt_apd_position_cm /= gt_objects;
    report.gt_apd_angle_deg /= gt_objects;
  }
  return report;
}

std::string FormatGoalEvalReport(const GoalEvalReport& r) {
  std::string out = absl::StrFormat(
      "GoalNet on the held-out objects: %d objects, %d goals, %d goals drawn per goal from the "
      "prior\n\n",
      r.objects, r.goals, r.samples);
  absl::StrAppend(&out, "| figure | ours | paper |\n|---|---|---|\n");
  absl::StrAppendFormat(&out,
                        "| error, best of %d (position / forward angle) | %.2f cm / %.2f deg "
                        "| 6.04 cm / 2.29 deg |\n",
                        r.samples, r.best_position_cm, r.best_angle_deg);
  absl::StrAppendFormat(&out, "| error, mean over the %d | %.2f cm / %.2f deg | - |\n", r.samples,
                        r.mean_position_cm, r.mean_angle_deg);
  absl::StrAppendFormat(&out,
                        "| APD-pos / APD-rot, %d drawn goals | %.2f cm / %.2f deg "
                        "| 16.42 cm / 41.27 deg |\n",
                        r.samples, r.apd_position_cm, r.apd_angle_deg);
  absl::StrAppendFormat(&out,
                        "| APD-pos / APD-rot, ground truth | %.2f cm / %.2f deg "
                        "| 16.18 cm / 90.23 deg |\n",
                        r.gt_apd_position_cm, r.gt_apd_angle_deg);
  return out;
}

}  // namespace samp::training
