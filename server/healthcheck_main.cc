// samp-healthcheck: exits 0 iff the server reports SERVING for the service,
// for Docker HEALTHCHECK and Kubernetes exec probes (Debian has no
// grpc_health_probe). Prints the status, or the error, on one line.
#include <cstdio>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "server/config.h"
#include "server/health_probe.h"

ABSL_FLAG(std::string, address, "127.0.0.1:50051", "Server address, host:port.");
ABSL_FLAG(std::string, tls_ca_file, "",
          "PEM roots to verify the server's TLS certificate with ('system': the system's); "
          "empty: plaintext.");
ABSL_FLAG(std::string, tls_server_name, "",
          "Name the server's certificate must carry, when not the address's host (e.g. "
          "localhost when probing 127.0.0.1 inside a pod).");
ABSL_FLAG(std::string, service, samp::server::kServiceName,
          "Service whose status to check; empty for the whole server.");
ABSL_FLAG(double, timeout_seconds, 2.0, "Deadline for the whole check, connection included.");

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "Checks a SAMP server's gRPC health (grpc.health.v1.Health/Check). Exit 0 iff SERVING.");
  absl::ParseCommandLine(argc, argv);
  const std::string service = absl::GetFlag(FLAGS_service);
  absl::StatusOr<samp::server::ClientSecurity> security = samp::server::LoadClientSecurity(
      {absl::GetFlag(FLAGS_tls_ca_file), absl::GetFlag(FLAGS_tls_server_name), ""});
  if (!security.ok()) {
    std::printf("error: %s\n", security.status().ToString().c_str());
    return 1;
  }
  absl::StatusOr<samp::server::ServingStatus> status = samp::server::CheckHealth(
      absl::GetFlag(FLAGS_address), service, absl::GetFlag(FLAGS_timeout_seconds), *security);
  if (!status.ok()) {
    std::printf("error: %s\n", status.status().ToString().c_str());
    return 1;
  }
  const std::string_view name = samp::server::ServingStatusName(*status);
  std::printf("%.*s\n", static_cast<int>(name.size()), name.data());
  return *status == samp::server::ServingStatus::kServing ? 0 : 1;
}
