// samp-server: the SAMP motion service. Flags fill a ServerConfig (defaults
// are ServerConfig's); the networks load before the port opens, and a bad
// weight file is an error naming it (exit status 1); SIGTERM or SIGINT drains and stops it (health
// turns NOT_SERVING, calls are still accepted for --shutdown_notice_seconds, then calls in flight
// get --shutdown_grace_seconds), then it exits 0.
#include <pthread.h>
#include <signal.h>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/synchronization/mutex.h"
#include "server/config.h"
#include "server/server.h"

namespace {

const samp::server::ServerConfig kDefaults;
constexpr uint64_t kMiB = uint64_t{1} << 20;

}  // namespace

ABSL_FLAG(std::string, host, kDefaults.host,
          "Address to listen on (loopback by default; 0.0.0.0 for every interface, as the "
          "container does).");
ABSL_FLAG(int, port, kDefaults.port, "Port to listen on; 0 picks a free one (printed at start).");
ABSL_FLAG(int, worker_threads, kDefaults.worker_threads,
          "Threads for heavy work (mesh import, scene and navmesh builds).");
ABSL_FLAG(uint64_t, worker_queue, kDefaults.worker_queue_size,
          "Tasks that may wait for a worker; beyond it calls fail RESOURCE_EXHAUSTED.");
ABSL_FLAG(uint64_t, scene_store_mb, kDefaults.scene_store_bytes / kMiB,
          "Memory for stored scenes (MiB), those that sessions use included; least recently "
          "used idle scenes are evicted beyond it.");
ABSL_FLAG(double, shutdown_notice_seconds, kDefaults.shutdown_notice_seconds,
          "After SIGTERM, how long the server keeps accepting calls while its health "
          "service already reports NOT_SERVING (time for load balancers to notice).");
ABSL_FLAG(double, shutdown_grace_seconds, kDefaults.shutdown_grace_seconds,
          "After SIGTERM, how long calls in flight may take before they are cancelled.");
ABSL_FLAG(std::string, models_dir, "",
          "Directory holding motionnet.safetensors and goalnet.safetensors; empty: the "
          "repository's models/ this binary was built from.");
ABSL_FLAG(std::string, motionnet, "",
          "MotionNet weight file; empty: motionnet.safetensors in --models_dir.");
ABSL_FLAG(std::string, goalnet, "",
          "GoalNet weight file; empty: goalnet.safetensors in --models_dir.");
ABSL_FLAG(int, motion_threads, kDefaults.motion_threads,
          "Threads that compute the characters' frames (separate from --worker_threads).");
ABSL_FLAG(bool, compute_ahead, kDefaults.compute_ahead,
          "Compute real-time frames just before they are due and send them on time; false: "
          "compute them when due (frames arrive later by the batch's time).");
ABSL_FLAG(std::string, motion_kernel, kDefaults.motion_kernel,
          "MotionNet kernel: empty for the best exact (fp32) one this CPU runs, or v2, v3, v4, "
          "bf16 (reduced precision, about 1.8x the full-size network's speed where the CPU has "
          "AVX512_BF16).");
ABSL_FLAG(double, session_ttl_seconds, kDefaults.session_ttl_seconds,
          "A session not streamed, created or closed for this long is closed.");
ABSL_FLAG(uint64_t, max_sessions, kDefaults.limits.max_sessions,
          "Sessions open at once; CreateSession beyond it fails RESOURCE_EXHAUSTED.");
ABSL_FLAG(uint64_t, max_streams, kDefaults.limits.max_streams,
          "StepFrames streams running at once; beyond it they fail RESOURCE_EXHAUSTED.");
ABSL_FLAG(uint64_t, max_streams_per_connection, kDefaults.limits.max_streams_per_connection,
          "StepFrames streams running at once on one client connection.");
ABSL_FLAG(uint64_t, max_sessions_per_tenant, kDefaults.limits.max_sessions_per_tenant,
          "Sessions open at once of one tenant (with --tenants_file).");
ABSL_FLAG(uint64_t, max_streams_per_tenant, kDefaults.limits.max_streams_per_tenant,
          "StepFrames streams running at once of one tenant (with --tenants_file).");
ABSL_FLAG(std::string, tls_cert_file, kDefaults.tls_cert_file,
          "PEM certificate chain of the server; with --tls_key_file the port speaks TLS only. "
          "Empty: plaintext.");
ABSL_FLAG(std::string, tls_key_file, kDefaults.tls_key_file, "PEM private key of --tls_cert_file.");
ABSL_FLAG(std::string, tenants_file, kDefaults.tenants_file,
          "File of '<tenant> <token>' lines: every call must then carry 'authorization: Bearer "
          "<token>', and sees only its tenant's scenes and sessions. Empty: no tenants.");
ABSL_FLAG(double, stream_stall_seconds, kDefaults.stream_stall_seconds,
          "A StepFrames stream whose client takes no frame for this long is cancelled.");
ABSL_FLAG(uint32_t, max_frame_budget, kDefaults.limits.max_frame_budget,
          "Frames one StepFrames may ask for.");
ABSL_FLAG(int, max_goals, kDefaults.limits.max_goals, "Goals one SampleGoals may ask for.");
ABSL_FLAG(uint64_t, max_message_mb, kDefaults.limits.max_message_bytes / kMiB,
          "Largest request (MiB).");
ABSL_FLAG(uint64_t, max_objects, kDefaults.limits.max_objects, "Objects per scene.");
ABSL_FLAG(uint64_t, max_file_mb, kDefaults.limits.max_file_bytes / kMiB,
          "Largest mesh file (MiB).");
ABSL_FLAG(uint64_t, max_object_triangles, kDefaults.limits.max_object_triangles,
          "Triangles of one object's mesh.");
ABSL_FLAG(uint64_t, max_scene_triangles, kDefaults.limits.max_scene_triangles,
          "Triangles of all objects of a scene.");
ABSL_FLAG(uint64_t, max_occupancy_cells, kDefaults.limits.max_occupancy_cells,
          "Cells of a scene's occupancy field (extent / cell size, cubed).");
ABSL_FLAG(uint64_t, max_nav_heightfield_cells, kDefaults.limits.max_nav_heightfield_cells,
          "Columns of one navigation mesh's Recast heightfield.");
ABSL_FLAG(int, max_path_search_nodes, kDefaults.limits.max_path_search_nodes,
          "A* nodes one PlanPath may expand; a search cut short returns a partial path.");
ABSL_FLAG(int, max_path_waypoints, kDefaults.limits.max_path_waypoints,
          "Waypoints of one path; a longer path is cut and partial.");
ABSL_FLAG(uint64_t, max_agent_variants, kDefaults.limits.max_agent_variants,
          "Navigation meshes per scene (one per agent size asked for).");
ABSL_FLAG(uint64_t, max_nav_scene_columns, kDefaults.limits.max_nav_scene_columns,
          "Recast heightfield columns over all navigation meshes of one scene (its agent "
          "sizes together); a SetScene or a new agent size beyond it fails RESOURCE_EXHAUSTED.");
ABSL_FLAG(uint64_t, max_nav_spans, kDefaults.limits.max_nav_spans,
          "Recast spans of one navigation mesh (surfaces per column, summed; 16 bytes each).");
ABSL_FLAG(uint64_t, max_nav_layer_work, kDefaults.limits.max_nav_layer_work,
          "Layered work of one navigation mesh: the sum over its columns of their spans "
          "squared; stacked floors or slabs beyond it fail RESOURCE_EXHAUSTED.");
ABSL_FLAG(double, max_nav_build_seconds, kDefaults.limits.max_nav_build_seconds,
          "Time one navigation mesh build may take; beyond it RESOURCE_EXHAUSTED.");

namespace {

samp::server::ServerConfig ConfigFromFlags() {
  samp::server::ServerConfig config;
  config.host = absl::GetFlag(FLAGS_host);
  config.port = absl::GetFlag(FLAGS_port);
  config.worker_threads = absl::GetFlag(FLAGS_worker_threads);
  config.worker_queue_size = absl::GetFlag(FLAGS_worker_queue);
  config.scene_store_bytes = absl::GetFlag(FLAGS_scene_store_mb) * kMiB;
  config.shutdown_notice_seconds = absl::GetFlag(FLAGS_shutdown_notice_seconds);
  config.shutdown_grace_seconds = absl::GetFlag(FLAGS_shutdown_grace_seconds);
  const std::string models_dir = absl::GetFlag(FLAGS_models_dir).empty()
                                     ? samp::server::DefaultModelsDir()
                                     : absl::GetFlag(FLAGS_models_dir);
  config.motionnet_path =
      absl::GetFlag(FLAGS_motionnet).empty()
          ? samp::server::ModelPath(models_dir, samp::server::kMotionNetFileName)
          : absl::GetFlag(FLAGS_motionnet);
  config.goalnet_path = absl::GetFlag(FLAGS_goalnet).empty()
                            ? samp::server::ModelPath(models_dir, samp::server::kGoalNetFileName)
                            : absl::GetFlag(FLAGS_goalnet);
  config.motion_threads = absl::GetFlag(FLAGS_motion_threads);
  config.compute_ahead = absl::GetFlag(FLAGS_compute_ahead);
  config.motion_kernel = absl::GetFlag(FLAGS_motion_kernel);
  config.session_ttl_seconds = absl::GetFlag(FLAGS_session_ttl_seconds);
  config.stream_stall_seconds = absl::GetFlag(FLAGS_stream_stall_seconds);
  config.tls_cert_file = absl::GetFlag(FLAGS_tls_cert_file);
  config.tls_key_file = absl::GetFlag(FLAGS_tls_key_file);
  config.tenants_file = absl::GetFlag(FLAGS_tenants_file);
  samp::server::RequestLimits& limits = config.limits;
  limits.max_message_bytes = absl::GetFlag(FLAGS_max_message_mb) * kMiB;
  limits.max_objects = absl::GetFlag(FLAGS_max_objects);
  limits.max_file_bytes = absl::GetFlag(FLAGS_max_file_mb) * kMiB;
  limits.max_object_triangles = absl::GetFlag(FLAGS_max_object_triangles);
  limits.max_scene_triangles = absl::GetFlag(FLAGS_max_scene_triangles);
  limits.max_occupancy_cells = absl::GetFlag(FLAGS_max_occupancy_cells);
  limits.max_nav_heightfield_cells = absl::GetFlag(FLAGS_max_nav_heightfield_cells);
  limits.max_path_search_nodes = absl::GetFlag(FLAGS_max_path_search_nodes);
  limits.max_path_waypoints = absl::GetFlag(FLAGS_max_path_waypoints);
  limits.max_agent_variants = absl::GetFlag(FLAGS_max_agent_variants);
  limits.max_nav_scene_columns = absl::GetFlag(FLAGS_max_nav_scene_columns);
  limits.max_nav_spans = absl::GetFlag(FLAGS_max_nav_spans);
  limits.max_nav_layer_work = absl::GetFlag(FLAGS_max_nav_layer_work);
  limits.max_nav_build_seconds = absl::GetFlag(FLAGS_max_nav_build_seconds);
  limits.max_sessions = absl::GetFlag(FLAGS_max_sessions);
  limits.max_streams = absl::GetFlag(FLAGS_max_streams);
  limits.max_streams_per_connection = absl::GetFlag(FLAGS_max_streams_per_connection);
  limits.max_sessions_per_tenant = absl::GetFlag(FLAGS_max_sessions_per_tenant);
  limits.max_streams_per_tenant = absl::GetFlag(FLAGS_max_streams_per_tenant);
  limits.max_frame_budget = absl::GetFlag(FLAGS_max_frame_budget);
  limits.max_goals = absl::GetFlag(FLAGS_max_goals);
  return config;
}

}  // namespace

int main(int argc, char** argv) {
  // Debian's abseil checks every mutex acquisition for lock-order cycles
  // (1.4 % of a loaded server's CPU in samp-load-bench's profile); the
  // tests run with the check on, so a lock-order cycle still shows there.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  absl::SetProgramUsageMessage("The SAMP motion service (gRPC, samp.v1.MotionService).");
  absl::ParseCommandLine(argc, argv);
  const samp::server::ServerConfig config = ConfigFromFlags();
  if (absl::Status valid = config.Validate(); !valid.ok()) {
    std::fprintf(stderr, "samp-server: invalid flags: %s\n", valid.ToString().c_str());
    return 2;
  }

  // Blocked before any thread starts, so every thread inherits the mask and
  // the signals are only ever received by sigwait below: no work happens in a
  // signal handler.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  // An ignored signal is discarded even while blocked, so sigwait would never
  // see it; shells start background jobs with SIGINT ignored.
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);

  absl::StatusOr<std::unique_ptr<samp::server::Server>> server =
      samp::server::Server::Start(config);
  if (!server.ok()) {
    std::fprintf(stderr, "samp-server: %s\n", server.status().ToString().c_str());
    return 1;
  }
  std::fprintf(stderr, "samp-server: networks %s, %s\n", config.motionnet_path.c_str(),
               config.goalnet_path.c_str());
  // Scripts and tests read the port from this line when --port=0.
  std::printf("samp-server listening on %s:%d\n", config.host.c_str(), (*server)->port());
  std::fflush(stdout);

  std::thread stopper([&] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    std::fprintf(stderr, "samp-server: signal %d, draining (notice %.1f s, grace %.1f s)\n",
                 signal_number, config.shutdown_notice_seconds, config.shutdown_grace_seconds);
    // Further signals stay blocked and pending: a second SIGTERM does not cut
    // the grace period short (SIGKILL does).
    (*server)->Shutdown(config.shutdown_grace_seconds);
  });
  (*server)->Wait();
  stopper.join();
  server->reset();
  std::fprintf(stderr, "samp-server: stopped\n");
  return 0;
}
