// The trainers' configs as JSON files (docs/training.md, "Config files"):
// every field of GoalTrainerConfig and MotionTrainerConfig, the network's
// architecture included, so that a trained model directory can record the
// hyperparameters it was trained with (config.json) and a run can be
// repeated from that file.
//
// Format: one JSON object whose keys are the config's field names; nested
// structs (architecture) are nested objects, size lists are arrays of
// integers, activations are their weight-file names ("linear", "elu",
// "relu"; nn::ActivationName). An optional "trainer" key ("goalnet" or
// "motionnet") guards against handing one trainer the other's file; the
// writers always write it. Example: training/configs/goalnet-default.json.
//
// Reading: a key missing from the file keeps the config's default. Every
// error is InvalidArgument and starts with `what` (the file name): an
// unknown key (a misspelt key must not be silently ignored), a repeated
// key, a value of the wrong type or out of its type's range, malformed JSON
// (with line and column), a file over kMaxConfigFileBytes; the config read
// is then checked with its Validate(), whose message follows `what`. A
// missing file is NotFound.
//
// Writing: the same keys in declaration order, indented; doubles are
// written so that they read back bit for bit (round trip tested). Thread
// safety: all functions are reentrant.
#ifndef SAMP_TRAINING_TRAIN_CONFIG_H_
#define SAMP_TRAINING_TRAIN_CONFIG_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "training/goal_trainer.h"
#include "training/motion_trainer.h"

namespace samp::training {

// Config files are a few hundred bytes; the limit only bounds a wrong file.
inline constexpr int64_t kMaxConfigFileBytes = 1 << 20;

// The file name a trainer writes into its output directory.
inline constexpr std::string_view kConfigFileName = "config.json";

absl::StatusOr<GoalTrainerConfig> ParseGoalTrainerConfig(std::string_view json,
                                                         std::string_view what);
absl::StatusOr<GoalTrainerConfig> ReadGoalTrainerConfig(const std::string& path);
std::string GoalTrainerConfigJson(const GoalTrainerConfig& config);

absl::StatusOr<MotionTrainerConfig> ParseMotionTrainerConfig(std::string_view json,
                                                             std::string_view what);
absl::StatusOr<MotionTrainerConfig> ReadMotionTrainerConfig(const std::string& path);
std::string MotionTrainerConfigJson(const MotionTrainerConfig& config);

// Writes `text` to "<path>.partial" and renames it to `path`, creating the
// parent directory if missing, so a reader never sees half a file.
// Errors: Internal naming the path.
absl::Status WriteFileAtomically(const std::string& path, std::string_view text);

}  // namespace samp::training

#endif  // SAMP_TRAINING_TRAIN_CONFIG_H_
