// Uses the installed client library: prints its version, then calls a port
// where nothing listens and prints the error code, which must be UNAVAILABLE.
#include <cstring>
#include <iostream>

#include "samp/client/client.h"

int main() {
  std::cout << "samp client version " << samp::client::Version() << "\n";
  if (std::strcmp(samp::client::Version(), SAMP_CLIENT_VERSION) != 0) {
    std::cerr << "header version " << SAMP_CLIENT_VERSION << " != library version\n";
    return 1;
  }
  samp::client::ClientOptions options;
  options.timeout_seconds = 10;
  // Port 1 (tcpmux) is privileged and not served here: the connection is
  // refused at once.
  std::unique_ptr<samp::client::Client> client =
      samp::client::Client::Connect("127.0.0.1:1", options);
  const samp::client::Result<samp::client::Path> path =
      client->PlanPath("no-such-scene", {0, 0, 0}, {1, 0, 1});
  if (path.ok()) {
    std::cerr << "PlanPath succeeded against a closed port\n";
    return 1;
  }
  std::cout << "PlanPath error: " << samp::client::ErrorCodeName(path.error().code) << " ("
            << path.error().message << ")\n";
  return path.error().code == samp::client::ErrorCode::kUnavailable ? 0 : 1;
}
