#include "tests/core/motion/demo_world.h"

#include <utility>

#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "core/scene/scene.h"

namespace samp::motion::testing {
namespace {

absl::StatusOr<std::shared_ptr<const World>> Build() {
  const std::string models = SAMP_SOURCE_DIR "/models/";
  absl::StatusOr<std::unique_ptr<const model::MotionNet>> motion_net =
      model::MotionNet::Load(models + "motionnet.safetensors");
  if (!motion_net.ok()) return motion_net.status();
  absl::StatusOr<std::unique_ptr<const model::GoalNet>> goal_net =
      model::GoalNet::Load(models + "goalnet.safetensors");
  if (!goal_net.ok()) return goal_net.status();
  absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
      furniture::Catalog::Open(std::string(furniture::kDefaultCc0Library));
  if (!catalog.ok()) return catalog.status();
  absl::StatusOr<std::vector<furniture::PlacedObject>> room = furniture::BuildDemoRoom(**catalog);
  if (!room.ok()) return room.status();
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
      scene::Scene::Build(furniture::ToObjectInputs(*room), scene::SceneBuildOptions{});
  if (!scene.ok()) return scene.status();
  nav::AgentParams agent;
  agent.radius = kDemoAgentRadius;
  return BuildWorld(std::shared_ptr<const scene::Scene>(*std::move(scene)), agent,
                    std::shared_ptr<const model::MotionNet>(*std::move(motion_net)),
                    std::shared_ptr<const model::GoalNet>(*std::move(goal_net)));
}

}  // namespace

const absl::StatusOr<std::shared_ptr<const World>>& DemoWorld() {
  static const auto* world = new absl::StatusOr<std::shared_ptr<const World>>(Build());
  return *world;
}

}  // namespace samp::motion::testing
