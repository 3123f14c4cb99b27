// Object File Format (ASCII). Our own line-based parser rather than
// CGAL::IO::read_OFF: CGAL 5.5's File_scanner_OFF reads face sizes and
// indices as doubles and converts them with static_cast<std::size_t>, which
// is undefined behaviour for negative or huge values (UBSan: "1e+30 is
// outside the range of representable values" at File_scanner_OFF.h:718);
// "1e30 0 1 2" is then accepted as an empty face, an index "2.7" silently
// becomes 2, and each polygon is resized to the file's count before anything
// is checked. Declared counts can be checked up front, but per-face values
// cannot without parsing the faces, which is all of the format.
#include <algorithm>
#include <string_view>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/base/quote.h"
#include "core/scene/mesh_import_internal.h"

namespace samp::scene::internal {
namespace {

// The next line that has content once comments ('#' to the end of the line)
// are removed.
bool NextContentLine(LineReader* reader, std::string_view* line) {
  std::string_view raw;
  while (reader->NextLine(&raw)) {
    raw = raw.substr(0, raw.find('#'));
    std::string_view probe = raw, token;
    if (NextToken(&probe, &token)) {
      *line = raw;
      return true;
    }
  }
  return false;
}

struct OffHeader {
  bool homogeneous = false;  // 4OFF: x y z w
  uint64_t vertices = 0;
  uint64_t faces = 0;
};

absl::Status ParseKeyword(std::string_view keyword, OffHeader* header) {
  std::string_view k = keyword;
  auto take = [&k](std::string_view prefix) {
    if (k.substr(0, prefix.size()) != prefix) return false;
    k.remove_prefix(prefix.size());
    return true;
  };
  take("ST");  // texture coordinates, colours and normals follow the
  take("C");   // position on the same line and are ignored
  take("N");
  header->homogeneous = take("4");
  if (take("n")) return absl::InvalidArgumentError("n-dimensional OFF (nOFF) is not supported");
  if (k != "OFF") {
    return absl::InvalidArgumentError(absl::StrFormat(
        "the file does not start with an OFF keyword (got %s)", QuoteForError(keyword)));
  }
  return absl::OkStatus();
}

absl::Status ParseOff(std::string_view bytes, MeshBuilder* builder, LineReader* reader) {
  OffHeader header;
  std::string_view line, token;
  if (!NextContentLine(reader, &line)) return absl::InvalidArgumentError("the file is empty");
  NextToken(&line, &token);
  if (absl::Status s = ParseKeyword(token, &header); !s.ok()) return s;
  std::string_view probe = line;
  const bool counts_on_keyword_line = NextToken(&probe, &token);
  if (counts_on_keyword_line && token == "BINARY") {
    return absl::InvalidArgumentError("binary OFF is not supported");
  }
  // The counts may follow the keyword on its own line or the next one.
  if (!counts_on_keyword_line && !NextContentLine(reader, &line)) {
    return absl::InvalidArgumentError("the file ends before the vertex and face counts");
  }
  std::string_view counts[2];
  for (std::string_view& c : counts) {
    if (!NextToken(&line, &c)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("line %d: expected the vertex and face counts", reader->line_number()));
    }
  }
  if (!ParseUint64(counts[0], &header.vertices) || !ParseUint64(counts[1], &header.faces)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("line %d: counts %s %s are not non-negative integers",
                        reader->line_number(), QuoteForError(counts[0]), QuoteForError(counts[1])));
  }
  const ImportLimits& limits = builder->limits();
  if (header.vertices > limits.max_vertices) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "header declares %d vertices, over the limit of %d", header.vertices, limits.max_vertices));
  }
  if (header.faces > limits.max_triangles) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("header declares %d faces, over the limit of %d triangles", header.faces,
                        limits.max_triangles));
  }
  // Each face line needs at least 8 bytes ("3 0 1 2\n"): a header claiming
  // more cannot make us reserve for it.
  const uint64_t plausible_faces = std::min<uint64_t>(header.faces, bytes.size() / 8);
  if (absl::Status s = builder->ReserveTriangles(plausible_faces); !s.ok()) return s;

  for (uint64_t v = 0; v < header.vertices; ++v) {
    if (!NextContentLine(reader, &line)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("the file ends after %d of %d vertices", v, header.vertices));
    }
    double c[4] = {0, 0, 0, 1};
    const int needed = header.homogeneous ? 4 : 3;
    for (int i = 0; i < needed; ++i) {
      if (!NextToken(&line, &token) || !ParseDouble(token, &c[i])) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "line %d: vertex %d needs %d numeric coordinates", reader->line_number(), v, needed));
      }
    }
    absl::Status s = builder->AddVertex(c[0] / c[3], c[1] / c[3], c[2] / c[3]);
    if (!s.ok()) return WithContext(s, absl::StrFormat("line %d", reader->line_number()));
  }

  std::vector<uint64_t> polygon;
  for (uint64_t f = 0; f < header.faces; ++f) {
    if (!NextContentLine(reader, &line)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("the file ends after %d of %d faces", f, header.faces));
    }
    const size_t line_number = reader->line_number();
    uint64_t size = 0;
    if (!NextToken(&line, &token) || !ParseUint64(token, &size)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("line %d: face %d does not start with its vertex count", line_number, f));
    }
    if (size < 3) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "line %d: face %d has %d vertices, at least 3 needed", line_number, f, size));
    }
    if (size - 2 > limits.max_triangles) {
      return absl::ResourceExhaustedError(absl::StrFormat(
          "line %d: face %d has %d vertices, over the triangle limit", line_number, f, size));
    }
    polygon.clear();
    for (uint64_t i = 0; i < size; ++i) {
      uint64_t index = 0;
      if (!NextToken(&line, &token)) {
        return absl::InvalidArgumentError(absl::StrFormat(
            "line %d: face %d declares %d vertices but lists %d", line_number, f, size, i));
      }
      if (!ParseUint64(token, &index)) {
        return absl::InvalidArgumentError(
            absl::StrFormat("line %d: face %d index %s is not a non-negative integer", line_number,
                            f, QuoteForError(token)));
      }
      polygon.push_back(index);
    }
    absl::Status s = builder->AddPolygon(polygon);
    if (!s.ok()) return WithContext(s, absl::StrFormat("line %d: face %d", line_number, f));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<TriangleMesh> ReadOff(std::string_view bytes, const ImportLimits& limits) {
  MeshBuilder builder(limits);
  LineReader reader(bytes);
  if (absl::Status s = ParseOff(bytes, &builder, &reader); !s.ok()) return WithContext(s, "OFF");
  absl::StatusOr<TriangleMesh> mesh = std::move(builder).Finish();
  if (!mesh.ok()) return WithContext(mesh.status(), "OFF");
  return mesh;
}

}  // namespace samp::scene::internal
