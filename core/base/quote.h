// Client bytes in errors and log lines: a short, escaped excerpt, never the
// bytes themselves. A client can send megabytes in one token or id, and
// terminal escape sequences; an error echoing them whole would not fit in
// gRPC's trailers (the client then sees RESOURCE_EXHAUSTED about metadata
// instead of the error) and would write them raw into the server's log.
#ifndef SAMP_CORE_BASE_QUOTE_H_
#define SAMP_CORE_BASE_QUOTE_H_

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"

namespace samp {

// `s` quoted, C-escaped and cut after kQuotedChars of it: "'abc'",
// "'0123...' (10485760 bytes)", "'\x1b[31m'".
inline constexpr size_t kQuotedChars = 40;
inline std::string QuoteForError(std::string_view s) {
  // Debian's abseil has its own string_view type.
  const absl::string_view shown(s.data(), std::min(s.size(), kQuotedChars));
  if (s.size() <= kQuotedChars) return absl::StrCat("'", absl::CHexEscape(shown), "'");
  return absl::StrCat("'", absl::CHexEscape(shown), "...' (", s.size(), " bytes)");
}

// A line for a log or an error message: control bytes (below 0x20, and
// 0x7f) written as \xNN, and at most `max_bytes` of the line kept, with how
// many were left out. Other bytes (UTF-8 text) stay as they are.
inline std::string BoundedLine(std::string_view line, size_t max_bytes = 4096) {
  std::string out;
  const std::string_view kept = line.substr(0, max_bytes);
  out.reserve(kept.size());
  for (const char c : kept) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  if (line.size() > kept.size()) {
    absl::StrAppend(&out, "... (", line.size() - kept.size(), " more bytes)");
  }
  return out;
}

}  // namespace samp

#endif  // SAMP_CORE_BASE_QUOTE_H_
