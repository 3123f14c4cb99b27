// The demo room (core/furniture) as a motion World with the shipped models,
// built once per test binary. Tests skip when Debian's CC0 furniture library
// is not installed.
#ifndef SAMP_TESTS_CORE_MOTION_DEMO_WORLD_H_
#define SAMP_TESTS_CORE_MOTION_DEMO_WORLD_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/motion/world.h"
#include "core/scene/scene.h"
#include "gtest/gtest.h"

namespace samp::motion::testing {

// The agent radius of the studio's room recordings (studio/scenarios.h).
inline constexpr float kDemoAgentRadius = 0.3f;

// The shared world, or the error that prevented it (NotFound when the
// furniture library is missing). Thread-safe after the first call.
const absl::StatusOr<std::shared_ptr<const World>>& DemoWorld();

// A world over `objects` with the shipped models (loaded once) and the
// same agent radius.
absl::StatusOr<std::shared_ptr<const World>> WorldOf(std::vector<scene::ObjectInput> objects);

// A fixture on DemoWorld(): skipped without the furniture library, failed
// on any other error; world_ is set otherwise.
class DemoWorldTest : public ::testing::Test {
 protected:
  void SetUp() override;
  std::shared_ptr<const World> world_;
};

}  // namespace samp::motion::testing

#endif  // SAMP_TESTS_CORE_MOTION_DEMO_WORLD_H_
