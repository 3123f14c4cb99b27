// The SAMP gRPC server, in-process: what samp-server's main() runs and what
// integration tests start on a loopback port.
#ifndef SAMP_SERVER_SERVER_H_
#define SAMP_SERVER_SERVER_H_

#include <memory>

#include "absl/status/statusor.h"
#include "server/config.h"

namespace samp::server {

class Server {
 public:
  // Builds and starts listening (health service with kServiceName SERVING,
  // reflection, the MotionService). Error if the port cannot be bound or the
  // config is invalid.
  static absl::StatusOr<std::unique_ptr<Server>> Start(const ServerConfig& config);
  ~Server();  // Shutdown() if not done yet

  // The port actually bound (differs from config.port when that was 0).
  int port() const;

  // Graceful stop: health reports NOT_SERVING, new calls get UNAVAILABLE,
  // in-flight calls get up to `grace_seconds` to finish, then are cancelled.
  // Idempotent; thread-safe.
  void Shutdown(double grace_seconds);

  // Blocks until Shutdown() has completed.
  void Wait();

  struct Impl;

 private:
  explicit Server(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace samp::server

#endif  // SAMP_SERVER_SERVER_H_
