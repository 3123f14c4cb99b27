// The networks a server runs: loaded once at start (or handed in by tests and
// benchmarks that load them once for many servers), immutable, shared by
// every session and thread.
#ifndef SAMP_SERVER_MODELS_H_
#define SAMP_SERVER_MODELS_H_

#include <memory>

#include "absl/status/statusor.h"
#include "server/config.h"

namespace samp::model {
class MotionNet;
class GoalNet;
}  // namespace samp::model

namespace samp::server {

struct ServerModels {
  std::shared_ptr<const model::MotionNet> motion_net;  // non-null to start a server
  std::shared_ptr<const model::GoalNet> goal_net;      // non-null to start a server
};

// Loads config.motionnet_path and config.goalnet_path (docs/weights.md),
// MotionNet packed for config.motion_kernel.
// Errors: those of MotionNet::Load / GoalNet::Load, the message starting with
// the config field and the path ("motionnet_path '/opt/x': ..."), so that a
// bad or missing file is a clear startup error; FailedPrecondition starting
// "motion_kernel 'bf16'" when this CPU does not run the variant asked for.
absl::StatusOr<ServerModels> LoadServerModels(const ServerConfig& config);

}  // namespace samp::server

#endif  // SAMP_SERVER_MODELS_H_
