#include "server/models.h"

#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"

namespace samp::server {
namespace {

absl::Status WithFile(const char* field, const std::string& path, const absl::Status& status) {
  return absl::Status(status.code(),
                      absl::StrCat(field, " '", path, "': cannot load: ", status.message()));
}

}  // namespace

absl::StatusOr<ServerModels> LoadServerModels(const ServerConfig& config) {
  ServerModels models;
  absl::StatusOr<std::unique_ptr<const model::MotionNet>> motion_net =
      model::MotionNet::Load(config.motionnet_path);
  if (!motion_net.ok()) {
    return WithFile("motionnet_path", config.motionnet_path, motion_net.status());
  }
  models.motion_net = *std::move(motion_net);
  absl::StatusOr<std::unique_ptr<const model::GoalNet>> goal_net =
      model::GoalNet::Load(config.goalnet_path);
  if (!goal_net.ok()) return WithFile("goalnet_path", config.goalnet_path, goal_net.status());
  models.goal_net = *std::move(goal_net);
  return models;
}

}  // namespace samp::server
