#include "server/client_security.h"

#include <utility>

#include "core/base/read_file.h"
#include "server/tenants.h"

namespace samp::server {

absl::StatusOr<ClientSecurity> LoadClientSecurity(const ClientSecurityFiles& files) {
  ClientSecurity security;
  if (!files.tls_ca_file.empty()) {
    grpc::SslCredentialsOptions ssl;
    if (files.tls_ca_file != "system") {
      absl::StatusOr<std::string> roots = ReadSmallFile(files.tls_ca_file, "tls_ca_file");
      if (!roots.ok()) return roots.status();
      ssl.pem_root_certs = *std::move(roots);
    }
    security.credentials = grpc::SslCredentials(ssl);
    security.tls = true;
    security.root_certificates_pem = ssl.pem_root_certs;
    security.server_name = files.tls_server_name;
  }
  if (!files.token_file.empty()) {
    absl::StatusOr<std::string> token = ReadTokenFile(files.token_file, "token_file");
    if (!token.ok()) return token.status();
    security.token = *std::move(token);
  }
  return security;
}

std::shared_ptr<grpc::Channel> ClientSecurity::Channel(const std::string& address,
                                                       grpc::ChannelArguments args) const {
  if (!server_name.empty()) args.SetSslTargetNameOverride(server_name);
  return grpc::CreateCustomChannel(address, credentials, args);
}

void ClientSecurity::Authorize(grpc::ClientContext* context) const {
  if (!token.empty()) context->AddMetadata(kAuthorizationKey, kBearerPrefix + token);
}

}  // namespace samp::server
