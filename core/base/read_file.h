// Small files a program is pointed at (keys, certificates, tokens, tenant
// lists): read whole, but never more than a bound, so that a wrong path (a
// device, a log) is an error rather than an unbounded read.
#ifndef SAMP_CORE_BASE_READ_FILE_H_
#define SAMP_CORE_BASE_READ_FILE_H_

#include <cstddef>
#include <fstream>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace samp {

// The bytes of `path`. Errors name `what` (e.g. the flag) and the path:
// NotFound when it cannot be opened, InvalidArgument when it is longer
// than `max_bytes` or cannot be read.
inline absl::StatusOr<std::string> ReadSmallFile(const std::string& path, const char* what,
                                                 size_t max_bytes = size_t{1} << 20) {
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) {
    return absl::NotFoundError(absl::StrCat(what, ": cannot open '", path, "'"));
  }
  std::string bytes(max_bytes + 1, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in.bad()) return absl::InvalidArgumentError(absl::StrCat(what, ": cannot read '", path, "'"));
  bytes.resize(static_cast<size_t>(in.gcount()));
  if (bytes.size() > max_bytes) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": '", path, "' is longer than ", max_bytes, " bytes"));
  }
  return bytes;
}

// Whether `token` is one word of printable ASCII (no space, no control
// byte): what a bearer token may hold.
inline bool IsPrintableAsciiWord(absl::string_view token) {
  for (const char c : token) {
    if (c <= ' ' || c > '~') return false;
  }
  return true;
}

// A bearer token kept in a file (so that it shows in no command line): the
// file's bytes without surrounding white space. Errors as ReadSmallFile's,
// and InvalidArgument naming `what` when the token is empty or holds bytes
// outside printable ASCII.
inline absl::StatusOr<std::string> ReadTokenFile(const std::string& path, const char* what) {
  absl::StatusOr<std::string> bytes = ReadSmallFile(path, what, 4096);
  if (!bytes.ok()) return bytes.status();
  const absl::string_view token = absl::StripAsciiWhitespace(*bytes);
  if (token.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": '", path, "' holds no token"));
  }
  if (!IsPrintableAsciiWord(token)) {
    return absl::InvalidArgumentError(absl::StrCat(
        what, ": '", path, "' holds more than one token, or bytes that are not printable ASCII"));
  }
  return std::string(token);
}

}  // namespace samp

#endif  // SAMP_CORE_BASE_READ_FILE_H_
