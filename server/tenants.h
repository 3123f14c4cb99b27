// Who a call comes from: the tenants of a server and their bearer tokens
// (docs/reliability.md, "Tenants and TLS").
//
// A server given a tenants file admits only calls that carry one of its
// tokens ("authorization: Bearer <token>" in the call's metadata); every
// scene and session then belongs to the tenant that made it, and another
// tenant gets NOT_FOUND for it. A server without one has a single unnamed
// tenant and admits every call (a trusted network, the tests, the demo).
#ifndef SAMP_SERVER_TENANTS_H_
#define SAMP_SERVER_TENANTS_H_

#include <string>
#include <string_view>
#include <unordered_map>

#include "absl/status/statusor.h"

namespace samp::server {

// The metadata key a call's token travels in, and the scheme before it.
inline constexpr char kAuthorizationKey[] = "authorization";
inline constexpr char kBearerPrefix[] = "Bearer ";

// [Limit] a token's length, and a tenant name's (letters, digits, '_', '-', '.').
inline constexpr size_t kMinTokenChars = 16;
inline constexpr size_t kMaxTokenChars = 512;
inline constexpr size_t kMaxTenantNameChars = 64;
// [Limit] lines of a tenants file.
inline constexpr size_t kMaxTenants = 10'000;

// Immutable once built; thread-safe.
class Tenants {
 public:
  // No tenants file: one unnamed tenant, every call admitted.
  Tenants() = default;

  // Parses a tenants file's text: one tenant a line, "<name> <token>"
  // separated by white space; blank lines and lines starting with '#' are
  // skipped. Errors (InvalidArgument) name the line, never quote a token:
  // a malformed line, a bad name, a token shorter than kMinTokenChars or
  // longer than kMaxTokenChars or with bytes outside printable ASCII, a name
  // or token given twice, no tenant at all.
  static absl::StatusOr<Tenants> Parse(std::string_view text);
  // Reads and parses `path`; errors name it.
  static absl::StatusOr<Tenants> FromFile(const std::string& path);

  // Whether calls must carry a token.
  bool enabled() const { return !by_token_digest_.empty(); }
  size_t size() const { return by_token_digest_.size(); }

  // The tenant whose token `authorization` (the metadata value, nullptr when
  // the call has none) carries; "" when !enabled(). Errors:
  // Unauthenticated, saying what is missing or wrong (never the token).
  absl::StatusOr<std::string> Authenticate(const std::string* authorization) const;

 private:
  // Tokens are looked up by their SHA-256, so no comparison of a secret
  // runs over the secret's bytes.
  std::unordered_map<std::string, std::string> by_token_digest_;  // digest -> tenant name
};

}  // namespace samp::server

#endif  // SAMP_SERVER_TENANTS_H_
