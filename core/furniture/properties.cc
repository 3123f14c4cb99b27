#include "core/furniture/properties.h"

#include <cstdint>
#include <map>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace samp::furniture {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\f'; }
bool IsEol(char c) { return c == '\n' || c == '\r'; }

// A logical line: natural lines joined at continuations, leading whitespace
// and the continuation backslashes removed, escapes still in place.
struct LogicalLine {
  std::string chars;  // ISO-8859-1 bytes
  int line = 0;
};

// Splits `text` into logical lines the way Java's Properties.LineReader does,
// dropping blank and comment lines.
absl::StatusOr<std::vector<LogicalLine>> SplitLogicalLines(std::string_view text) {
  std::vector<LogicalLine> lines;
  size_t i = 0;
  int line_number = 1;
  const size_t n = text.size();
  // Consumes one end of line at `i` (\n, \r or \r\n).
  auto consume_eol = [&]() {
    if (text[i] == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
    ++i;
    ++line_number;
  };
  while (i < n) {
    while (i < n && IsBlank(text[i])) ++i;
    if (i == n) break;
    if (IsEol(text[i])) {
      consume_eol();
      continue;
    }
    if (text[i] == '#' || text[i] == '!') {
      while (i < n && !IsEol(text[i])) ++i;
      if (i < n) consume_eol();
      continue;
    }
    LogicalLine logical;
    logical.line = line_number;
    while (true) {
      // Reads one natural line; a backslash escapes the next character, so
      // only an odd run at the end continues the line.
      bool preceding_backslash = false;
      while (i < n && !IsEol(text[i])) {
        const char c = text[i++];
        logical.chars.push_back(c);
        preceding_backslash = c == '\\' && !preceding_backslash;
      }
      if (!preceding_backslash) {
        if (i < n) consume_eol();
        break;
      }
      logical.chars.pop_back();
      if (i == n) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "line %d: the text ends inside a line continuation (trailing backslash)", line_number));
      }
      consume_eol();
      while (i < n && IsBlank(text[i])) ++i;
    }
    lines.push_back(std::move(logical));
  }
  return lines;
}

void AppendUtf8(uint32_t code_point, std::string* out) {
  if (code_point < 0x80) {
    out->push_back(static_cast<char>(code_point));
  } else if (code_point < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (code_point >> 6)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3F)));
  } else if (code_point < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (code_point >> 12)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (code_point >> 18)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((code_point >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (code_point & 0x3F)));
  }
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Resolves the escapes of one key or value (Java's loadConvert) and converts
// ISO-8859-1 to UTF-8.
absl::StatusOr<std::string> Unescape(std::string_view chars, int line, absl::string_view what) {
  std::string out;
  out.reserve(chars.size());
  uint32_t pending_high_surrogate = 0;
  auto error = [&](absl::string_view message) {
    return absl::InvalidArgumentError(absl::StrCat("line ", line, ": ", what, ": ", message));
  };
  size_t i = 0;
  while (i < chars.size()) {
    uint32_t unit = static_cast<unsigned char>(chars[i++]);
    if (unit == '\\') {
      if (i == chars.size()) return error("ends with a lone backslash");
      const char e = chars[i++];
      switch (e) {
        case 't':
          unit = '\t';
          break;
        case 'n':
          unit = '\n';
          break;
        case 'r':
          unit = '\r';
          break;
        case 'f':
          unit = '\f';
          break;
        case 'u': {
          if (chars.size() - i < 4) return error("malformed \\uXXXX escape (needs 4 hex digits)");
          unit = 0;
          for (int k = 0; k < 4; ++k) {
            const int h = HexValue(chars[i++]);
            if (h < 0) return error("malformed \\uXXXX escape (needs 4 hex digits)");
            unit = unit * 16 + static_cast<uint32_t>(h);
          }
          break;
        }
        default:
          unit = static_cast<unsigned char>(e);
      }
    }
    // UTF-16 code units from \u escapes: pair the surrogates.
    if (pending_high_surrogate != 0) {
      if (unit < 0xDC00 || unit > 0xDFFF) return error("high surrogate without a low surrogate");
      AppendUtf8(0x10000 + ((pending_high_surrogate - 0xD800) << 10) + (unit - 0xDC00), &out);
      pending_high_surrogate = 0;
      continue;
    }
    if (unit >= 0xD800 && unit <= 0xDBFF) {
      pending_high_surrogate = unit;
      continue;
    }
    if (unit >= 0xDC00 && unit <= 0xDFFF) return error("low surrogate without a high surrogate");
    AppendUtf8(unit, &out);
  }
  if (pending_high_surrogate != 0) return error("high surrogate without a low surrogate");
  return out;
}

}  // namespace

absl::StatusOr<std::vector<Property>> ParseProperties(std::string_view text,
                                                      const PropertiesLimits& limits) {
  if (text.size() > limits.max_bytes) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "properties text has %d bytes, more than the limit of %d", text.size(), limits.max_bytes));
  }
  SAMP_ASSIGN_OR_RETURN(std::vector<LogicalLine> lines, SplitLogicalLines(text));
  if (lines.size() > limits.max_properties) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("properties text has %d pairs, more than the limit of %d", lines.size(),
                        limits.max_properties));
  }
  std::vector<Property> properties;
  properties.reserve(lines.size());
  std::map<std::string, int, std::less<>> first_line_of_key;
  for (const LogicalLine& logical : lines) {
    const std::string& s = logical.chars;
    size_t key_end = 0;
    size_t value_start = s.size();
    bool has_separator = false;
    bool preceding_backslash = false;
    for (; key_end < s.size(); ++key_end) {
      const char c = s[key_end];
      if (!preceding_backslash && (c == '=' || c == ':')) {
        value_start = key_end + 1;
        has_separator = true;
        break;
      }
      if (!preceding_backslash && IsBlank(c)) {
        value_start = key_end + 1;
        break;
      }
      preceding_backslash = c == '\\' && !preceding_backslash;
    }
    while (value_start < s.size()) {
      const char c = s[value_start];
      if (!IsBlank(c)) {
        if (has_separator || (c != '=' && c != ':')) break;
        has_separator = true;
      }
      ++value_start;
    }
    Property property;
    property.line = logical.line;
    SAMP_ASSIGN_OR_RETURN(property.key,
                          Unescape(std::string_view(s).substr(0, key_end), logical.line, "key"));
    SAMP_ASSIGN_OR_RETURN(property.value,
                          Unescape(std::string_view(s).substr(value_start), logical.line,
                                   absl::StrCat("value of '", property.key, "'")));
    const auto [it, inserted] = first_line_of_key.emplace(property.key, logical.line);
    if (!inserted) {
      return absl::InvalidArgumentError(
          absl::StrFormat("line %d: duplicate key '%s' (first at line %d)", logical.line,
                          property.key, it->second));
    }
    properties.push_back(std::move(property));
  }
  return properties;
}

}  // namespace samp::furniture
