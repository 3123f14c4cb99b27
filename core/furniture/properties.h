// A reader of Java properties text (java.util.Properties.load), the format of
// Sweet Home 3D's PluginFurnitureCatalog.properties.
#ifndef SAMP_CORE_FURNITURE_PROPERTIES_H_
#define SAMP_CORE_FURNITURE_PROPERTIES_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace samp::furniture {

// One key/value pair, both UTF-8, escapes resolved.
struct Property {
  std::string key;
  std::string value;
  int line = 0;  // 1-based line where the pair starts
};

struct PropertiesLimits {
  size_t max_bytes = 16u << 20;     // [Limit: > 0] of the whole text
  size_t max_properties = 100'000;  // [Limit: > 0]
};

// Parses `text` the way Properties.load(InputStream) does:
//  - lines end with \n, \r or \r\n; leading spaces, tabs and form feeds are
//    skipped; a line whose first other character is '#' or '!' is a comment;
//  - a line ending in an odd number of backslashes continues on the next line
//    (whose leading whitespace is skipped); comment lines never continue;
//  - the key ends at the first unescaped '=', ':' or whitespace; then
//    whitespace, at most one '=' or ':', and whitespace are skipped;
//  - escapes \t \n \r \f \uXXXX (UTF-16 surrogate pairs combine), and a
//    backslash before any other character stands for that character;
//  - bytes are ISO-8859-1 (as Java reads an InputStream) and come out as UTF-8.
// Stricter than Java, because a catalog that Java would read differently from
// what its author meant is better refused: duplicate keys, malformed \u
// escapes, lone surrogates and a continuation at the end of the text are
// InvalidArgument errors naming the line. Over `limits`: ResourceExhausted.
// Pairs are returned in file order.
absl::StatusOr<std::vector<Property>> ParseProperties(std::string_view text,
                                                      const PropertiesLimits& limits = {});

}  // namespace samp::furniture

#endif  // SAMP_CORE_FURNITURE_PROPERTIES_H_
