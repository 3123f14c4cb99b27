// The part of TrainGoalNet and TrainMotionNet that does not depend on the
// network: the output folder, resuming, the epoch loop with its checkpoint
// and loss records, and the export. Header-only (a template over the
// trainer); no torch here.
#ifndef SAMP_TRAINING_EPOCH_LOOP_H_
#define SAMP_TRAINING_EPOCH_LOOP_H_

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <system_error>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace samp::training::internal {

// Trains `trainer` (GoalTrainer, MotionTrainer) to `epochs` epochs into
// `out_dir` (created if missing): with `resume` it first restores
// out_dir/checkpoint.pt (NotFound without one); after every epoch it writes
// the checkpoint and calls `record(out_dir/losses.csv)`, which writes the
// curve's files; a resumed run with nothing left to train records once, so
// its files follow the code that wrote them. Then the trainer's Export() is
// saved as out_dir/`weights_file`. `Result` has history, weights_path and
// seconds (the wall time since `start`). `name` prefixes progress lines.
template <typename Result, typename Trainer>
absl::StatusOr<Result> RunEpochs(const char* name, Trainer* trainer, int epochs,
                                 const std::string& out_dir, const std::string& weights_file,
                                 bool resume, std::ostream* progress,
                                 const std::function<absl::Status(const std::string&)>& record,
                                 std::chrono::steady_clock::time_point start) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) return absl::InternalError(absl::StrCat(out_dir, ": ", error.message()));
  const std::string checkpoint = out_dir + "/checkpoint.pt";
  const std::string csv = out_dir + "/losses.csv";
  if (resume) {
    SAMP_RETURN_IF_ERROR(trainer->LoadCheckpoint(checkpoint));
    if (progress != nullptr) {
      *progress << absl::StrFormat("%s: resumed %s after epoch %d of %d\n", name, checkpoint,
                                   trainer->epochs_done(), epochs);
    }
  }
  const int first_epoch = trainer->epochs_done();
  while (trainer->epochs_done() < epochs) {
    SAMP_RETURN_IF_ERROR(trainer->TrainEpoch(progress).status());
    SAMP_RETURN_IF_ERROR(trainer->SaveCheckpoint(checkpoint));
    SAMP_RETURN_IF_ERROR(record(csv));
  }
  if (trainer->epochs_done() == first_epoch && first_epoch > 0) SAMP_RETURN_IF_ERROR(record(csv));
  Result result;
  result.history = trainer->history();
  result.weights_path = out_dir + "/" + weights_file;
  SAMP_ASSIGN_OR_RETURN(auto net, trainer->Export());
  SAMP_RETURN_IF_ERROR(net->Save(result.weights_path));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace samp::training::internal

#endif  // SAMP_TRAINING_EPOCH_LOOP_H_
