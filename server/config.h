// The server's configuration: one struct with defaults, units and limits,
// validated once. Flags are read only in main.cc and copied into it.
#ifndef SAMP_SERVER_CONFIG_H_
#define SAMP_SERVER_CONFIG_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/status.h"

namespace samp::server {

// The gRPC service name, registered with the standard health service too.
inline constexpr char kServiceName[] = "samp.v1.MotionService";
inline constexpr int kDefaultPort = 50051;

// Limits on everything a client can size. Over a limit: RESOURCE_EXHAUSTED
// (except a request over max_message_bytes, which gRPC itself rejects with
// RESOURCE_EXHAUSTED before the service sees it).
struct RequestLimits {
  size_t max_message_bytes = 256u << 20;  // [Limit: 1 .. INT_MAX] one gRPC request
  size_t max_objects = 512;               // [Limit: > 0] objects per scene
  size_t max_file_bytes = 64u << 20;      // [Limit: > 0] one mesh file
  // One object after import; also bounds its vertices (3 per triangle).
  size_t max_object_triangles = 2'000'000;       // [Limit: > 0]
  size_t max_scene_triangles = 4'000'000;        // [Limit: > 0] all objects
  size_t max_occupancy_cells = 64u << 20;        // [Limit: > 0] scene extent / cell size cubed
  size_t max_nav_heightfield_cells = 16u << 20;  // [Limit: > 0] Recast columns per navmesh
  int max_path_search_nodes = 4096;  // [Limit: 4 .. 65535] Detour A* node pool per query
  int max_path_waypoints = 256;      // [Limit: 2 .. 65535] a longer path is partial
  size_t max_agent_variants = 8;     // [Limit: > 0] navmeshes per scene (agent sizes)
};

struct ServerConfig {
  std::string host = "0.0.0.0";  // [Limit: non-empty] address to listen on
  int port = kDefaultPort;       // [Limit: 0 .. 65535] 0 = pick a free port (tests)
  int worker_threads = 2;        // [Limit: 1 .. 256] the service's own pool for heavy work
  // [Limit: > 0] tasks waiting for a worker; beyond it: RESOURCE_EXHAUSTED.
  size_t worker_queue_size = 64;
  size_t scene_store_bytes = size_t{4} << 30;  // [Limit: > 0] LRU-evicted beyond this
  // After SIGTERM the health service says NOT_SERVING at once, but calls are
  // still accepted for this long, so that load balancers and probes see the
  // change and stop routing here before new calls would be refused.
  double shutdown_notice_seconds = 0.0;  // [Units: s] [Limit: 0 .. 300]
  double shutdown_grace_seconds = 10.0;  // [Units: s] [Limit: >= 0] drain time after SIGTERM
  RequestLimits limits;

  // Errors name the field, e.g. "port: must be in [0, 65535], got -1".
  absl::Status Validate() const;
};

}  // namespace samp::server

#endif  // SAMP_SERVER_CONFIG_H_
