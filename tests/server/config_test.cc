#include "server/config.h"

#include <climits>
#include <cmath>
#include <functional>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::server {
namespace {

using ::testing::HasSubstr;

TEST(ServerConfigTest, DefaultsAreValid) { EXPECT_TRUE(ServerConfig().Validate().ok()); }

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
        BadField{"limits.max_path_search_nodes",
                 [](ServerConfig& c) { c.limits.max_path_search_nodes = 0; }},
        BadField{"limits.max_path_waypoints",
                 [](ServerConfig& c) { c.limits.max_path_waypoints = 1; }}));

}  // namespace
}  // namespace samp::server
