// `samp step` and `samp demo` against an in-process server with the shipped
// models: the files they write read back (BVH with core/bvh, the top view
// with cairo) and their reports. Skips without Debian's CC0 furniture
// library (both build the demo room from it).
#include <cairo.h>

#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "client/cli/args.h"
#include "client/cli/demo.h"
#include "client/cli/step.h"
#include "core/bvh/bvh.h"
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
