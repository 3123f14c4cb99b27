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
  if (!config.motion_kernel.empty()) {
    // Validate() checked the name.
    absl::StatusOr<model::KernelIsa> isa = model::ParseKernelIsa(config.motion_kernel);
    if (!isa.ok()) return isa.status();
    if (*isa != (*motion_net)->kernel()) {
      absl::StatusOr<std::unique_ptr<const model::MotionNet>> repacked =
          (*motion_net)->WithKernel(*isa);
      if (!repacked.ok()) {
        return absl::Status(repacked.status().code(),
                            absl::StrCat("motion_kernel '", config.motion_kernel,
                                         "': ", repacked.status().message()));
      }
      motion_net = std::move(repacked);
    }
  }
  models.motion_net = *std::move(motion_net);
  absl::StatusOr<std::unique_ptr<const model::GoalNet>> goal_net =
      model::GoalNet::Load(config.goalnet_path);
  if (!goal_net.ok()) return WithFile("goalnet_path", config.goalnet_path, goal_net.status());
  models.goal_net = *std::move(goal_net);
  return models;
}

}  // namespace samp::server
