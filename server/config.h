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
  // [Limit: > 0] Recast columns over all of a scene's navmeshes together:
  // a build's time grows with its columns (16 M take about 5.7 s), and
  // without this the agent sizes multiplied it (8 x 16 M). SetScene checks
  // the default agent's before the scene is built, each new agent size its
  // own before its navmesh is (nav::NavMeshSet).
  size_t max_nav_scene_columns = 32u << 20;
  // [Limit: > 0] One navmesh's Recast spans, layered work and time
  // (nav::NavBuildOptions): surfaces stacked above one another cost the
  // square of their count per column (12 floor slabs over 100 x 100 m:
  // 830 M, 6.2 s); the layered bound allows about 2 s more than a single
  // floor. Spans are checked while rasterising, the layered work after.
  size_t max_nav_spans = 64u << 20;
  size_t max_nav_layer_work = 256u << 20;
  double max_nav_build_seconds = 60;  // [Units: s] [Limit: > 0 .. 3600]
  // Characters (docs/sessions.md).
  size_t max_sessions = 1000;               // [Limit: > 0] open sessions, all scenes together
  size_t max_streams = 500;                 // [Limit: > 0] StepFrames calls running at once
  size_t max_streams_per_connection = 100;  // [Limit: > 0] of them on one client connection
  // With a tenants file (ServerConfig::tenants_file), each tenant's share:
  // one tenant cannot take every character or stream. The single unnamed
  // tenant of a server without one has the whole of max_sessions and
  // max_streams.
  size_t max_sessions_per_tenant = 500;  // [Limit: > 0]
  size_t max_streams_per_tenant = 250;   // [Limit: > 0]
  // [Limit: 1 .. 2^31 - 1] frames one StepFrames may ask for (10 min at 30 fps).
  uint32_t max_frame_budget = 30 * 600;
  int max_goals = 64;  // [Limit: 1 .. kMaxGoalsLimit] goals per SampleGoals
};

// GoalNet's own bound on goals per evaluation (model::GoalNetLimits::kMaxGoals;
// the service asserts the two agree).
inline constexpr int kMaxGoalsLimit = 4096;

// The shipped weights' directory this build was configured with (the
// repository's models/, SAMP_DEFAULT_MODELS_DIR), and the file names in it.
inline constexpr char kMotionNetFileName[] = "motionnet.safetensors";
inline constexpr char kGoalNetFileName[] = "goalnet.safetensors";
std::string DefaultModelsDir();
// `dir` + "/" + `file` (`dir` without a trailing slash needed).
std::string ModelPath(const std::string& dir, const std::string& file);

struct ServerConfig {
  // [Limit: non-empty] address to listen on: loopback unless told otherwise
  // (the container and Kubernetes manifests pass --host=0.0.0.0).
  std::string host = "127.0.0.1";
  int port = kDefaultPort;  // [Limit: 0 .. 65535] 0 = pick a free port (tests)
  int worker_threads = 2;   // [Limit: 1 .. 256] the service's own pool for heavy work
  // [Limit: > 0] tasks waiting for a worker; beyond it: RESOURCE_EXHAUSTED.
  size_t worker_queue_size = 64;
  size_t scene_store_bytes = size_t{4} << 30;  // [Limit: > 0] LRU-evicted beyond this
  // After SIGTERM the health service says NOT_SERVING at once, but calls are
  // still accepted for this long, so that load balancers and probes see the
  // change and stop routing here before new calls would be refused.
  double shutdown_notice_seconds = 0.0;  // [Units: s] [Limit: 0 .. 300]
  double shutdown_grace_seconds = 10.0;  // [Units: s] [Limit: >= 0] drain time after SIGTERM
  // The networks' weight files (docs/weights.md), loaded once at start.
  std::string motionnet_path =
      ModelPath(DefaultModelsDir(), kMotionNetFileName);                       // [Limit: non-empty]
  std::string goalnet_path = ModelPath(DefaultModelsDir(), kGoalNetFileName);  // [Limit: non-empty]
  // Threads that evaluate the characters' frames (the scheduler's thread plus
  // motion_threads - 1 helpers), separate from the worker pool so that scene
  // builds never delay a frame.
  int motion_threads = 2;  // [Limit: 1 .. 256]
  // Real-time frames are computed shortly before they are due and written at
  // their due time (server/frame_scheduler.h); false: computed at their due
  // time and written when computed, later by the batch's time, but a
  // cancelled stream's character is then no frame further than its client
  // saw, apart from a frame whose write was in flight.
  bool compute_ahead = true;
  // MotionNet's kernel variant (core/model/kernel_isa.h): empty for the
  // engine's default (the best exact fp32 variant this CPU runs, or the
  // SAMP_KERNEL environment variable's), else "v2", "v3", "v4" or "bf16":
  // bf16 weights and inputs with fp32 sums, frames within about 0.1 % of
  // fp32's, about 1.8 times the full-size network's throughput
  // (docs/performance.md, docs/quality.md). [Limit: empty or one of those]
  std::string motion_kernel;
  // A session nobody streams, creates or closes for this long is closed.
  double session_ttl_seconds = 600.0;  // [Units: s] [Limit: > 0 .. 2592000 (30 days)]
  // A StepFrames call whose client takes no frame (its write does not
  // complete) for this long is cancelled and its session freed.
  double stream_stall_seconds = 5.0;  // [Units: s] [Limit: 0.1 .. 3600]
  // TLS (docs/reliability.md, "Tenants and TLS"): the server's certificate
  // chain and private key, PEM files read at start; both empty: plaintext.
  std::string tls_cert_file;  // [Limit: empty, or both non-empty]
  std::string tls_key_file;
  // The tenants and their bearer tokens (server/tenants.h), read at start;
  // empty: one unnamed tenant and no tokens.
  std::string tenants_file;
  RequestLimits limits;

  // Errors name the field, e.g. "port: must be in [0, 65535], got -1".
  absl::Status Validate() const;
};

}  // namespace samp::server

#endif  // SAMP_SERVER_CONFIG_H_
