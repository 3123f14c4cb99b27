#include "tests/core/motion/demo_world.h"

#include <utility>

#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "core/scene/scene.h"

namespace samp::motion::testing {
namespace {

struct Models {
  absl::Status status;
  std::shared_ptr<const model::MotionNet> motion_net;
  std::shared_ptr<const model::GoalNet> goal_net;
};

const Models& ShippedModels() {
  static const Models* models = [] {
    auto* m = new Models;
    const std::string dir = SAMP_SOURCE_DIR "/models/";
    absl::StatusOr<std::unique_ptr<const model::MotionNet>> motion_net =
        model::MotionNet::Load(dir + "motionnet.safetensors");
    absl::StatusOr<std::unique_ptr<const model::GoalNet>> goal_net =
        model::GoalNet::Load(dir + "goalnet.safetensors");
    if (!motion_net.ok()) {
      m->status = motion_net.status();
    } else if (!goal_net.ok()) {
      m->status = goal_net.status();
    } else {
      m->motion_net = *std::move(motion_net);
      m->goal_net = *std::move(goal_net);
    }
    return m;
  }();
  return *models;
}

absl::StatusOr<std::shared_ptr<const World>> Build() {
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene = furniture::BuildDemoScene();
  if (!scene.ok()) return scene.status();
  const Models& models = ShippedModels();
  if (!models.status.ok()) return models.status;
  nav::AgentParams agent;
  agent.radius = kDemoAgentRadius;
  return BuildWorld(std::shared_ptr<const scene::Scene>(*std::move(scene)), agent,
                    models.motion_net, models.goal_net);
}

}  // namespace

absl::StatusOr<std::shared_ptr<const World>> WorldOf(std::vector<scene::ObjectInput> objects) {
  const Models& models = ShippedModels();
  if (!models.status.ok()) return models.status;
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
      scene::Scene::Build(std::move(objects), scene::SceneBuildOptions{});
  if (!scene.ok()) return scene.status();
  nav::AgentParams agent;
  agent.radius = kDemoAgentRadius;
  return BuildWorld(std::shared_ptr<const scene::Scene>(*std::move(scene)), agent,
                    models.motion_net, models.goal_net);
}

const absl::StatusOr<std::shared_ptr<const World>>& DemoWorld() {
  static const auto* world = new absl::StatusOr<std::shared_ptr<const World>>(Build());
  return *world;
}

void DemoWorldTest::SetUp() {
  const auto& world = DemoWorld();
  if (!world.ok() && world.status().code() == absl::StatusCode::kNotFound) {
    GTEST_SKIP() << world.status();
  }
  ASSERT_TRUE(world.ok()) << world.status();
  world_ = *world;
}

}  // namespace samp::motion::testing
