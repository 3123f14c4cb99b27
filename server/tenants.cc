#include "server/tenants.h"

#include <openssl/evp.h>

#include <cstdlib>
#include <unordered_set>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/base/quote.h"
#include "core/base/read_file.h"

namespace samp::server {
namespace {

std::string Sha256(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  // SHA-256 of in-memory bytes cannot fail unless OpenSSL is broken.
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &size, EVP_sha256(), nullptr) != 1) {
    std::abort();
  }
  return std::string(reinterpret_cast<const char*>(digest), size);
}

bool ValidName(std::string_view name) {
  if (name.empty() || name.size() > kMaxTenantNameChars) return false;
  for (const char c : name) {
    if (!absl::ascii_isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') {
      return false;
    }
  }
  return true;
}

bool ValidToken(std::string_view token) {
  return token.size() >= kMinTokenChars && token.size() <= kMaxTokenChars &&
         IsPrintableAsciiWord(absl::string_view(token.data(), token.size()));
}

}  // namespace

absl::StatusOr<Tenants> Tenants::Parse(std::string_view text) {
  Tenants tenants;
  std::unordered_set<std::string> names;
  size_t line_number = 0;
  for (const absl::string_view raw :
       absl::StrSplit(absl::string_view(text.data(), text.size()), '\n')) {
    ++line_number;
    const absl::string_view line = absl::StripAsciiWhitespace(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<absl::string_view> fields =
        absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    const std::string where = absl::StrCat("tenants file line ", line_number);
    if (fields.size() != 2) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": expected '<name> <token>', got ", fields.size(), " fields"));
    }
    const std::string name(fields[0]);
    const std::string token(fields[1]);
    if (!ValidName(name)) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": tenant name ", QuoteForError(name),
                                                     " must be 1 to ", kMaxTenantNameChars,
                                                     " letters, digits, '_', '-' or '.'"));
    }
    if (!ValidToken(token)) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": the token of tenant '", name, "' must be ", kMinTokenChars, " to ",
                       kMaxTokenChars,
                       " printable ASCII characters without spaces (e.g. 32 random hex "
                       "digits: openssl rand -hex 16)"));
    }
    if (!names.insert(name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": tenant '", name, "' is listed twice"));
    }
    if (!tenants.by_token_digest_.emplace(Sha256(token), name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": the token of tenant '", name, "' is another tenant's token too"));
    }
    if (tenants.size() > kMaxTenants) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": more than ", kMaxTenants, " tenants"));
    }
  }
  if (!tenants.enabled()) {
    return absl::InvalidArgumentError(
        "tenants file: no tenant in it (one '<name> <token>' line each)");
  }
  return tenants;
}

absl::StatusOr<Tenants> Tenants::FromFile(const std::string& path) {
  // A tenants file is kilobytes; the bound keeps a wrong path from being read whole.
  absl::StatusOr<std::string> text = ReadSmallFile(path, "tenants_file", 4u << 20);
  if (!text.ok()) return text.status();
  absl::StatusOr<Tenants> tenants = Parse(*text);
  if (!tenants.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("tenants_file '", path, "': ", tenants.status().message()));
  }
  return tenants;
}

absl::StatusOr<std::string> Tenants::Authenticate(const std::string* authorization) const {
  if (!enabled()) return std::string();
  if (authorization == nullptr) {
    return absl::UnauthenticatedError(
        absl::StrCat(kAuthorizationKey, ": missing; this server admits calls with 'authorization: ",
                     kBearerPrefix, "<token>' in their metadata"));
  }
  const absl::string_view value(*authorization);
  if (!absl::StartsWith(value, kBearerPrefix)) {
    return absl::UnauthenticatedError(
        absl::StrCat(kAuthorizationKey, ": must be '", kBearerPrefix, "<token>'"));
  }
  const absl::string_view token = value.substr(sizeof(kBearerPrefix) - 1);
  auto it = by_token_digest_.find(Sha256(std::string_view(token.data(), token.size())));
  if (it == by_token_digest_.end()) {
    return absl::UnauthenticatedError(
        absl::StrCat(kAuthorizationKey, ": not a token of this server's tenants"));
  }
  return it->second;
}

}  // namespace samp::server
