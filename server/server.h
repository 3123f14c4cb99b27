// The SAMP gRPC server, in-process: what samp-server's main() runs and what
// integration tests start on a loopback port.
#ifndef SAMP_SERVER_SERVER_H_
#define SAMP_SERVER_SERVER_H_

#include <cstdint>
#include <memory>

#include "absl/status/statusor.h"
#include "server/config.h"
#include "server/models.h"
#include "server/stream_stats.h"

namespace samp::server {

class Server {
 public:
  // Loads the networks from config.motionnet_path / goalnet_path
  // (LoadServerModels), then Start(config, models).
  static absl::StatusOr<std::unique_ptr<Server>> Start(const ServerConfig& config);
  // Builds and starts listening (health service with kServiceName SERVING,
  // reflection, the MotionService) with networks loaded by the caller (tests
  // and benchmarks share one load among many servers); the config's model
  // paths are not read. Errors: the config is invalid, a network is null
  // (InvalidArgument naming "models.motion_net"), the TLS or tenants file
  // cannot be read or parsed (naming its flag), the port cannot be bound.
  static absl::StatusOr<std::unique_ptr<Server>> Start(const ServerConfig& config,
                                                       ServerModels models);
  ~Server();  // Shutdown() if not done yet

  // The port actually bound (differs from config.port when that was 0).
  int port() const;

  // Graceful stop: health reports NOT_SERVING, new calls get UNAVAILABLE,
  // every StepFrames stream ends with END_REASON_SESSION_CLOSED, other
  // in-flight calls get up to `grace_seconds` to finish, then are cancelled.
  // Idempotent; thread-safe.
  void Shutdown(double grace_seconds);

  // Blocks until Shutdown() has completed.
  void Wait();

  // The frame scheduler's counters and latencies (docs/sessions.md).
  // Thread-safe.
  StreamStats stream_stats() const;
  // Sessions open now (expired ones count until they are noticed).
  size_t open_sessions() const;
  // SetScene builds stopped early because every caller had cancelled or
  // passed its deadline (docs/reliability.md).
  uint64_t builds_abandoned() const;

  struct Impl;

 private:
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace samp::server

#endif  // SAMP_SERVER_SERVER_H_
