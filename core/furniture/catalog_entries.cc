#include <cmath>
#include <map>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "core/base/status_macros.h"
#include "core/furniture/catalog.h"

namespace samp::furniture {
namespace {

// The fields of one entry, by name ("width"), with their properties.
using EntryFields = std::map<std::string, const Property*, std::less<>>;

// Splits "width#12" into ("width", 12). False for keys Sweet Home 3D would
// never read as an entry field: no '#', or not a canonical positive index.
bool SplitIndexedKey(absl::string_view key, absl::string_view* field, int* index) {
  const size_t hash = key.rfind('#');
  if (hash == absl::string_view::npos || hash == 0) return false;
  const absl::string_view digits = key.substr(hash + 1);
  if (digits.empty() || digits.size() > 9 || digits[0] == '0') return false;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
  }
  if (!absl::SimpleAtoi(digits, index)) return false;
  *field = key.substr(0, hash);
  return true;
}

class EntryParser {
 public:
  EntryParser(int index, const EntryFields& fields, const CatalogLimits& limits)
      : index_(index), fields_(fields), limits_(limits) {
    if (const Property* id = Find("id"); id != nullptr) id_ = id->value;
  }

  absl::StatusOr<CatalogEntry> Parse() {
    CatalogEntry entry;
    entry.index = index_;
    SAMP_ASSIGN_OR_RETURN(entry.id, Required("id"));
    const size_t hash = entry.id.rfind('#');
    entry.short_id = hash == std::string::npos ? entry.id : entry.id.substr(hash + 1);
    if (entry.short_id.empty()) return Error("id", "has an empty short id after its last '#'");
    SAMP_ASSIGN_OR_RETURN(entry.name, Required("name"));
    SAMP_ASSIGN_OR_RETURN(entry.category, Required("category"));
    entry.tags = Optional("tags");
    entry.creator = Optional("creator");
    SAMP_ASSIGN_OR_RETURN(entry.model, ModelPath());
    SAMP_ASSIGN_OR_RETURN(entry.width, Size("width"));
    SAMP_ASSIGN_OR_RETURN(entry.depth, Size("depth"));
    SAMP_ASSIGN_OR_RETURN(entry.height, Size("height"));
    SAMP_ASSIGN_OR_RETURN(entry.model_rotation, ModelRotation());
    return entry;
  }

  absl::Status Error(absl::string_view field, absl::string_view message) const {
    std::string who = absl::StrCat("entry ", index_);
    if (!id_.empty()) absl::StrAppend(&who, " ('", id_, "')");
    return absl::InvalidArgumentError(absl::StrCat(who, ": ", field, "#", index_, " ", message));
  }

 private:
  const Property* Find(absl::string_view field) const {
    const auto it = fields_.find(field);
    return it == fields_.end() ? nullptr : it->second;
  }

  absl::StatusOr<std::string> Required(absl::string_view field) const {
    const Property* p = Find(field);
    if (p == nullptr) return Error(field, "is missing");
    if (absl::StripAsciiWhitespace(p->value).empty()) {
      return Error(field, absl::StrCat("is empty (line ", p->line, ")"));
    }
    return p->value;
  }

  std::string Optional(absl::string_view field) const {
    const Property* p = Find(field);
    return p == nullptr ? std::string() : p->value;
  }

  // A path inside the zip. Sweet Home 3D writes them from the archive root
  // with a leading '/'; anything that could leave the archive is refused.
  absl::StatusOr<std::string> ModelPath() const {
    SAMP_ASSIGN_OR_RETURN(std::string value, Required("model"));
    const int line = Find("model")->line;
    absl::string_view path = value;
    if (!path.empty() && path[0] == '/') path.remove_prefix(1);
    auto bad = [&](absl::string_view why) {
      return Error("model", absl::StrFormat("'%s' (line %d) %s", value, line, why));
    };
    if (path.empty()) return bad("names no file");
    if (path.find_first_of(absl::string_view("\\:\0", 3)) != absl::string_view::npos) {
      return bad("is not a plain path inside the library (backslash, ':' or NUL)");
    }
    for (absl::string_view segment : absl::StrSplit(path, '/')) {
      if (segment.empty() || segment == "." || segment == "..") {
        return bad("has an empty, '.' or '..' path segment");
      }
    }
    return std::string(path);
  }

  // A catalog size in centimetres, returned in metres.
  absl::StatusOr<float> Size(absl::string_view field) const {
    SAMP_ASSIGN_OR_RETURN(std::string text, Required(field));
    const int line = Find(field)->line;
    float cm = 0;
    if (!absl::SimpleAtof(text, &cm) || !std::isfinite(cm) || cm <= 0 ||
        cm > limits_.max_size * 100.0f) {
      return Error(field, absl::StrFormat("= '%s' (line %d) is not a size in (0, %g] cm", text,
                                          line, limits_.max_size * 100.0f));
    }
    return cm / 100.0f;
  }

  absl::StatusOr<Eigen::Matrix3f> ModelRotation() const {
    const Property* p = Find("modelRotation");
    if (p == nullptr) return Eigen::Matrix3f::Identity();
    const std::vector<absl::string_view> parts =
        absl::StrSplit(p->value, absl::ByAnyChar(" \t\f"), absl::SkipEmpty());
    auto bad = [&](absl::string_view why) {
      return Error("modelRotation", absl::StrFormat("= '%s' (line %d) %s", p->value, p->line, why));
    };
    if (parts.size() != 9) return bad("needs 9 numbers (a row-major 3x3 matrix)");
    Eigen::Matrix3f m;
    for (int i = 0; i < 9; ++i) {
      float v = 0;
      if (!absl::SimpleAtof(parts[i], &v) || !std::isfinite(v)) {
        return bad(absl::StrCat("has a non-number '", parts[i], "'"));
      }
      m(i / 3, i % 3) = v;
    }
    if (!(std::abs(m.determinant()) > 1e-6f)) return bad("is not invertible");
    return m;
  }

  int index_;
  const EntryFields& fields_;
  const CatalogLimits& limits_;
  std::string id_;
};

}  // namespace

absl::StatusOr<std::vector<CatalogEntry>> ParseCatalog(std::string_view properties_text,
                                                       const CatalogLimits& limits) {
  SAMP_ASSIGN_OR_RETURN(std::vector<Property> properties,
                        ParseProperties(properties_text, limits.properties));
  std::map<int, EntryFields> by_index;
  for (const Property& p : properties) {
    absl::string_view field;
    int index = 0;
    if (!SplitIndexedKey(p.key, &field, &index)) continue;
    EntryFields& fields = by_index[index];
    if (by_index.size() > limits.max_entries) {
      return absl::ResourceExhaustedError(
          absl::StrFormat("the catalog has more than the limit of %d entries", limits.max_entries));
    }
    // ParseProperties refuses duplicate keys, so each field appears once.
    fields.emplace(std::string(field), &p);
  }
  std::vector<CatalogEntry> entries;
  entries.reserve(by_index.size());
  std::map<std::string, int, std::less<>> index_of_short_id;
  for (const auto& [index, fields] : by_index) {
    EntryParser parser(index, fields, limits);
    SAMP_ASSIGN_OR_RETURN(CatalogEntry entry, parser.Parse());
    const auto [it, inserted] = index_of_short_id.emplace(entry.short_id, index);
    if (!inserted) {
      return parser.Error("id", absl::StrFormat("repeats the short id '%s' of entry %d",
                                                entry.short_id, it->second));
    }
    entries.push_back(std::move(entry));
  }
  return entries;
}

}  // namespace samp::furniture
