// How this project's own gRPC clients that do not use the client library
// (the health probe, the load bench, the tests) reach a server with TLS and
// tenants (docs/reliability.md, "Tenants and TLS"): the channel's
// credentials and the token every call carries.
#ifndef SAMP_SERVER_CLIENT_SECURITY_H_
#define SAMP_SERVER_CLIENT_SECURITY_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/grpcpp.h"

namespace samp::server {

// The files a client is pointed at, as its flags name them.
struct ClientSecurityFiles {
  // PEM roots the server's certificate must lead to; "system" for the
  // system's trusted roots; empty: plaintext.
  std::string tls_ca_file;
  // The name the server's certificate must carry when it is not the
  // address's host (e.g. connecting to 127.0.0.1 inside a pod).
  std::string tls_server_name;
  // A file holding the bearer token of a tenant; empty: none.
  std::string token_file;
};

// Default-constructed: plaintext, no token.
struct ClientSecurity {
  std::shared_ptr<grpc::ChannelCredentials> credentials =
      grpc::InsecureChannelCredentials();  // never null
  bool tls = false;
  std::string root_certificates_pem;  // empty with tls: the system's roots
  std::string server_name;
  std::string token;

  // A channel to `address` with these credentials and `args` (plus the
  // server name override).
  std::shared_ptr<grpc::Channel> Channel(const std::string& address,
                                         grpc::ChannelArguments args = {}) const;
  // Adds the token, if any, to a call's metadata.
  void Authorize(grpc::ClientContext* context) const;
};

// Reads the files. Errors name the flag (tls_ca_file, token_file) and the
// path: NotFound, InvalidArgument.
absl::StatusOr<ClientSecurity> LoadClientSecurity(const ClientSecurityFiles& files);

}  // namespace samp::server

#endif  // SAMP_SERVER_CLIENT_SECURITY_H_
