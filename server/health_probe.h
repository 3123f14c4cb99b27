// A client for the standard gRPC health service (grpc.health.v1.Health/Check):
// what samp-healthcheck runs for container and Kubernetes probes.
#ifndef SAMP_SERVER_HEALTH_PROBE_H_
#define SAMP_SERVER_HEALTH_PROBE_H_

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "server/client_security.h"

namespace samp::server {

// grpc.health.v1.HealthCheckResponse.ServingStatus.
enum class ServingStatus { kUnknown, kServing, kNotServing, kServiceUnknown };

std::string_view ServingStatusName(ServingStatus status);

// Asks the server at `address` ("host:port") for the status of `service`
// ("" = the whole server), waiting at most `timeout_seconds` (> 0) in total,
// connection included; over TLS when `security` says so (by default:
// plaintext).
// The health service admits calls without a tenant's token. Errors: the
// call's status, e.g. Unavailable (nothing listening, the server is
// shutting down, or a TLS handshake failed), DeadlineExceeded, NotFound (the
// server does not know `service`), InvalidArgument (bad timeout).
absl::StatusOr<ServingStatus> CheckHealth(const std::string& address, const std::string& service,
                                          double timeout_seconds,
                                          const ClientSecurity& security = {});

}  // namespace samp::server

#endif  // SAMP_SERVER_HEALTH_PROBE_H_
