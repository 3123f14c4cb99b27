// `samp step` and `samp demo` against an in-process server with the shipped
// models: the files they write read back (BVH with core/bvh, the top view
// with cairo) and their reports. Skips without Debian's CC0 furniture
// library (both build the demo room from it).
#include <cairo.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "client/cli/args.h"
#include "client/cli/demo.h"
#include "client/cli/motion.h"
#include "client/cli/motion_bvh.h"
#include "client/cli/scene_spec.h"
#include "client/cli/step.h"
#include "core/bvh/bvh.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "samp/client/client.h"
#include "server/config.h"
#include "server/server.h"

namespace samp::cli {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;

class CliStepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kDefaultLibrary)) {
      GTEST_SKIP() << "no furniture library at " << kDefaultLibrary;
    }
    server::ServerConfig config;
    config.host = "127.0.0.1";
    config.port = 0;
    config.motion_threads = 1;
    config.shutdown_grace_seconds = 1.0;
    absl::StatusOr<std::unique_ptr<server::Server>> server = server::Server::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    client::ClientOptions options;
    options.timeout_seconds = 120;
    client_ = client::Client::Connect("127.0.0.1:" + std::to_string(server_->port()), options);
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }

  StepArgs Parse(const std::vector<std::string>& args) {
    absl::StatusOr<Command> command = ParseCommandLine(args);
    EXPECT_TRUE(command.ok()) << command.status();
    return command.ok() ? std::get<StepArgs>(*command) : StepArgs{};
  }

  std::unique_ptr<server::Server> server_;
  std::unique_ptr<client::Client> client_;
  std::filesystem::path dir_;
};

TEST_F(CliStepTest, StepWritesABvhOfEveryStreamedFrameAndReportsEachCommand) {
  const std::string bvh_path = (dir_ / "step.bvh").string();
  const std::string png_path = (dir_ / "step.png").string();
  const StepArgs args =
      Parse({"step", "--server=unused:1", "--command=idle@20", "--command=walk-to:1.5,0@45",
             "--command=locomote:-1,0@15", "--out=" + bvh_path, "--top_view=" + png_path});
  std::ostringstream out, err;
  ASSERT_EQ(RunStep(*client_, args, out, err), 0) << out.str() << err.str();
  EXPECT_THAT(out.str(), HasSubstr("== command 1: idle@20"));
  EXPECT_THAT(out.str(), HasSubstr("== command 2: walk-to:1.5,0@45"));
  EXPECT_THAT(out.str(), ContainsRegex("plan: [0-9]+ waypoints"));
  EXPECT_THAT(out.str(), HasSubstr("outcome: budget exhausted"));
  EXPECT_THAT(out.str(), HasSubstr("phases: idle 0.67 s"));

  const absl::StatusOr<bvh::Bvh> motion = bvh::ReadBvhFile(bvh_path);
  ASSERT_TRUE(motion.ok()) << motion.status();
  // A walk may end early by reaching its target; idle and locomote run
  // their budgets.
  EXPECT_GE(motion->num_frames, 20 + 1 + 15);
  EXPECT_LE(motion->num_frames, 20 + 45 + 15);
  EXPECT_NEAR(motion->frame_time, 1.0 / 30.0, 1e-9);
  EXPECT_EQ(motion->joints.size(), 22u);
  EXPECT_GE(motion->FindJoint("pelvis"), 0);
  const bvh::BvhGlobalPose first = bvh::EvaluateFrame(*motion, 0);
  const int pelvis = motion->FindJoint("pelvis");
  EXPECT_GT(first.positions[pelvis].y(), 0.6f) << "standing: the pelvis is about 0.9 m up";

  cairo_surface_t* image = cairo_image_surface_create_from_png(png_path.c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  cairo_surface_destroy(image);
}

// The BVH shows what was streamed: its joints, evaluated from the root
// position and the local rotations, land near the streamed global positions.
TEST_F(CliStepTest, BvhOfAServerStreamReproducesTheStreamedJointPositions) {
  absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
      furniture::Catalog::Open(kDefaultLibrary);
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  const client::Result<client::SceneInfo> scene =
      client_->SetScene(ToSceneSpec(*furniture::BuildDemoRoom(**catalog)));
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const client::Result<client::SessionInfo> session =
      client_->CreateSession(scene.value().scene_id, client::SessionOptions{});
  ASSERT_TRUE(session.ok()) << session.error().message;
  Recording recording;
  ASSERT_TRUE(
      RunCommand(*client_, session.value().session_id, "sit",
                 client::Command{client::Interact{"sofa", client::Action::kSit, std::nullopt, {}}},
                 240, client::Pacing::kAsFastAsPossible, &recording)
          .ok());
  ASSERT_TRUE(recording.skeleton.has_value());
  const absl::StatusOr<bvh::Bvh> motion = MotionToBvh(*recording.skeleton, recording.frames);
  ASSERT_TRUE(motion.ok()) << motion.status();
  ASSERT_EQ(motion->num_frames, static_cast<int>(recording.frames.size()));
  float worst = 0;
  for (int f = 0; f < motion->num_frames; ++f) {
    const bvh::BvhGlobalPose pose = bvh::EvaluateFrame(*motion, f);
    const client::Vec3& root = recording.frames[f].global_positions[0];
    EXPECT_LT((pose.positions[0] - geometry::Vec3(root.x, root.y, root.z)).norm(), 1e-5f);
    for (size_t j = 0; j < recording.skeleton->joint_names.size(); ++j) {
      const client::Vec3& want = recording.frames[f].global_positions[j];
      const geometry::Vec3 got =
          pose.positions[motion->FindJoint(recording.skeleton->joint_names[j])];
      worst = std::max(worst, (got - geometry::Vec3(want.x, want.y, want.z)).norm());
    }
  }
  std::cout << "largest BVH vs streamed joint distance: " << worst << " m\n";
  // The stream's positions are forward kinematics of its rotations
  // (skeleton::FitRotationsToPositions in the controller), so the BVH
  // reproduces them up to float rounding and the BVH's decimals (about
  // 1e-6 m on this stream). A wrong convention (joint order, quaternion
  // layout, channel order) is off by decimetres.
  EXPECT_LT(worst, 1e-4f);
}

TEST_F(CliStepTest, StepReportsAnRpcErrorAndExitsOne) {
  const StepArgs args = Parse({"step", "--server=unused:1", "--command=sit:no_such_object",
                               "--out=" + (dir_ / "x.bvh").string()});
  std::ostringstream out, err;
  EXPECT_EQ(RunStep(*client_, args, out, err), 1);
  EXPECT_THAT(err.str(), HasSubstr("error: NOT_FOUND"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.bvh")) << "no frames, no file";
}

TEST_F(CliStepTest, DemoWritesTheMotionAndTheTopViewAndReportsEveryStep) {
  DemoArgs args;
  args.out_dir = (dir_ / "demo").string();
  std::ostringstream out, err;
  ASSERT_EQ(RunDemo(*client_, args, out, err), 0) << out.str() << err.str();
  const std::string text = out.str();
  EXPECT_THAT(text, HasSubstr("GoalNet: 8 sit goals on 'sofa'"));
  EXPECT_THAT(text, HasSubstr("-- step 1: sit on 'sofa'"));
  EXPECT_THAT(text, HasSubstr("-- step 2: stand up"));
  EXPECT_THAT(text, HasSubstr("-- step 3: lie down on 'bed'"));
  EXPECT_THAT(text, ContainsRegex("outcome: (reached|failed)"));
  EXPECT_THAT(text, HasSubstr("== motion summary"));

  const absl::StatusOr<bvh::Bvh> motion = bvh::ReadBvhFile(args.out_dir + "/demo.bvh");
  ASSERT_TRUE(motion.ok()) << motion.status();
  EXPECT_GT(motion->num_frames, 30);
  cairo_surface_t* image =
      cairo_image_surface_create_from_png((args.out_dir + "/top_view.png").c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image), 1200);
  EXPECT_EQ(cairo_image_surface_get_height(image), 900);
  cairo_surface_destroy(image);
}

}  // namespace
}  // namespace samp::cli
