#include "server/config.h"

#include <climits>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "core/model/kernel_isa.h"
#include "core/model/motion_net.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/models.h"

namespace samp::server {
namespace {

using ::testing::HasSubstr;

TEST(ServerConfigTest, DefaultsAreValid) { EXPECT_TRUE(ServerConfig().Validate().ok()); }

// Exposing the service is a decision (docs/reliability.md): by default only
// this machine can reach it.
TEST(ServerConfigTest, ListensOnLoopbackByDefault) { EXPECT_EQ(ServerConfig().host, "127.0.0.1"); }

struct BadField {
  std::string field;  // what the error must name
  std::function<void(ServerConfig&)> spoil;
};

class ServerConfigErrorTest : public ::testing::TestWithParam<BadField> {};

TEST_P(ServerConfigErrorTest, NamesTheField) {
  ServerConfig config;
  GetParam().spoil(config);
  const absl::Status status = config.Validate();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr(GetParam().field + ": ")) << status;
}

INSTANTIATE_TEST_SUITE_P(
    Fields, ServerConfigErrorTest,
    ::testing::Values(
        BadField{"host", [](ServerConfig& c) { c.host.clear(); }},
        BadField{"port", [](ServerConfig& c) { c.port = -1; }},
        BadField{"port", [](ServerConfig& c) { c.port = 65536; }},
        BadField{"worker_threads", [](ServerConfig& c) { c.worker_threads = 0; }},
        BadField{"worker_queue_size", [](ServerConfig& c) { c.worker_queue_size = 0; }},
        BadField{"scene_store_bytes", [](ServerConfig& c) { c.scene_store_bytes = 0; }},
        BadField{"shutdown_notice_seconds",
                 [](ServerConfig& c) { c.shutdown_notice_seconds = -1; }},
        BadField{"shutdown_notice_seconds",
                 [](ServerConfig& c) { c.shutdown_notice_seconds = std::nan(""); }},
        BadField{"shutdown_grace_seconds", [](ServerConfig& c) { c.shutdown_grace_seconds = -1; }},
        BadField{"shutdown_grace_seconds",
                 [](ServerConfig& c) { c.shutdown_grace_seconds = std::nan(""); }},
        BadField{"limits.max_message_bytes",
                 [](ServerConfig& c) { c.limits.max_message_bytes = size_t{INT_MAX} + 1; }},
        BadField{"limits.max_objects", [](ServerConfig& c) { c.limits.max_objects = 0; }},
        BadField{"limits.max_file_bytes", [](ServerConfig& c) { c.limits.max_file_bytes = 0; }},
        BadField{"limits.max_object_triangles",
                 [](ServerConfig& c) { c.limits.max_object_triangles = 0; }},
        BadField{"limits.max_scene_triangles",
                 [](ServerConfig& c) { c.limits.max_scene_triangles = 0; }},
        BadField{"limits.max_occupancy_cells",
                 [](ServerConfig& c) { c.limits.max_occupancy_cells = 0; }},
        BadField{"limits.max_nav_heightfield_cells",
                 [](ServerConfig& c) { c.limits.max_nav_heightfield_cells = 0; }},
        BadField{"limits.max_agent_variants",
                 [](ServerConfig& c) { c.limits.max_agent_variants = 0; }},
        BadField{"limits.max_nav_scene_columns",
                 [](ServerConfig& c) { c.limits.max_nav_scene_columns = 0; }},
        BadField{"limits.max_path_search_nodes",
                 [](ServerConfig& c) { c.limits.max_path_search_nodes = 0; }},
        BadField{"limits.max_path_waypoints",
                 [](ServerConfig& c) { c.limits.max_path_waypoints = 1; }},
        BadField{"motionnet_path", [](ServerConfig& c) { c.motionnet_path.clear(); }},
        BadField{"goalnet_path", [](ServerConfig& c) { c.goalnet_path.clear(); }},
        BadField{"motion_threads", [](ServerConfig& c) { c.motion_threads = 0; }},
        BadField{"motion_threads", [](ServerConfig& c) { c.motion_threads = 257; }},
        BadField{"motion_kernel", [](ServerConfig& c) { c.motion_kernel = "avx9"; }},
        BadField{"session_ttl_seconds", [](ServerConfig& c) { c.session_ttl_seconds = 0; }},
        BadField{"session_ttl_seconds",
                 [](ServerConfig& c) { c.session_ttl_seconds = std::nan(""); }},
        BadField{"session_ttl_seconds", [](ServerConfig& c) { c.session_ttl_seconds = 1e9; }},
        BadField{"limits.max_sessions", [](ServerConfig& c) { c.limits.max_sessions = 0; }},
        BadField{"limits.max_streams", [](ServerConfig& c) { c.limits.max_streams = 0; }},
        BadField{"limits.max_streams_per_connection",
                 [](ServerConfig& c) { c.limits.max_streams_per_connection = 0; }},
        BadField{"stream_stall_seconds", [](ServerConfig& c) { c.stream_stall_seconds = 0; }},
        BadField{"stream_stall_seconds",
                 [](ServerConfig& c) { c.stream_stall_seconds = std::nan(""); }},
        BadField{"limits.max_frame_budget", [](ServerConfig& c) { c.limits.max_frame_budget = 0; }},
        BadField{"limits.max_frame_budget",
                 [](ServerConfig& c) { c.limits.max_frame_budget = 0x80000000u; }},
        BadField{"limits.max_goals", [](ServerConfig& c) { c.limits.max_goals = 0; }},
        BadField{"limits.max_goals", [](ServerConfig& c) { c.limits.max_goals = 4097; }}));

TEST(ServerConfigTest, DefaultModelsAreTheRepositorysShippedWeights) {
  const ServerConfig config;
  EXPECT_EQ(config.motionnet_path, DefaultModelsDir() + "/motionnet.safetensors");
  EXPECT_EQ(config.goalnet_path, DefaultModelsDir() + "/goalnet.safetensors");
  EXPECT_TRUE(std::ifstream(config.motionnet_path).good()) << config.motionnet_path;
  EXPECT_TRUE(std::ifstream(config.goalnet_path).good()) << config.goalnet_path;
}

TEST(ServerConfigTest, MotionKernelPicksTheVariantTheModelsArePackedFor) {
  ServerConfig config;
  config.motion_kernel = "v2";  // every x86-64 CPU this program runs on has it
  absl::StatusOr<ServerModels> v2 = LoadServerModels(config);
  ASSERT_TRUE(v2.ok()) << v2.status();
  EXPECT_EQ(v2->motion_net->kernel(), model::KernelIsa::kV2);
  config.motion_kernel = "bf16";
  absl::StatusOr<ServerModels> bf16 = LoadServerModels(config);
  if (model::KernelIsaSupported(model::KernelIsa::kV4Bf16)) {
    ASSERT_TRUE(bf16.ok()) << bf16.status();
    EXPECT_EQ(bf16->motion_net->kernel(), model::KernelIsa::kV4Bf16);
  } else {
    EXPECT_EQ(bf16.status().code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_THAT(bf16.status().message(), ::testing::HasSubstr("motion_kernel 'bf16'"));
  }
  config.motion_kernel.clear();
  absl::StatusOr<ServerModels> fallback = LoadServerModels(config);
  ASSERT_TRUE(fallback.ok()) << fallback.status();
  EXPECT_EQ(fallback->motion_net->kernel(), model::DefaultKernelIsa());
}

TEST(ServerConfigTest, ModelPathJoinsWithOneSlash) {
  EXPECT_EQ(ModelPath("/opt/samp/models", "m.safetensors"), "/opt/samp/models/m.safetensors");
  EXPECT_EQ(ModelPath("/opt/samp/models/", "m.safetensors"), "/opt/samp/models/m.safetensors");
  EXPECT_EQ(ModelPath("", "m.safetensors"), "m.safetensors");
}

}  // namespace
}  // namespace samp::server
