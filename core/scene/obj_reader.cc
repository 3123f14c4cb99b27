// Wavefront OBJ. This is our own parser rather than CGAL::IO::read_OBJ
// because CGAL 5.5's reader, checked against the Sweet Home 3D CC0 library
// and hand-made inputs, (1) rejects the whole file on an `l` (polyline)
// statement, which 7 of the library's 175 models contain (pianoBench,
// stove, hotDog, ...); (2) stops reading a face at the first bad token and
// keeps the truncated polygon without reporting an error ("f 1 2 x3" becomes
// a 2-gon); (3) accepts an index one past the last vertex; (4) skips to the
// next face token with `ignore(256, ' ')`, so tab-separated faces misparse.
// For untrusted bytes we need every malformed face reported, and limits
// enforced while reading.
#include <string_view>
#include <vector>

#include "absl/strings/str_format.h"
#include "core/base/quote.h"
#include "core/scene/mesh_import_internal.h"

namespace samp::scene::internal {
namespace {

// Resolves one face token ("7", "7/2", "7//3", "-1/4/4") to a 0-based vertex
// index; OBJ indices are 1-based and negative ones count back from the last
// vertex defined so far.
absl::Status ParseFaceVertex(std::string_view token, size_t vertex_count, uint64_t* index) {
  const std::string_view head = token.substr(0, token.find('/'));
  int64_t value = 0;
  if (!ParseInt64(head, &value)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("face vertex %s does not start with an integer", QuoteForError(token)));
  }
  const int64_t n = static_cast<int64_t>(vertex_count);
  int64_t resolved;
  if (value > 0) {
    resolved = value - 1;
  } else if (value < 0) {
    resolved = value >= -n ? n + value : -1;
  } else {
    return absl::InvalidArgumentError("face vertex index 0 (OBJ indices start at 1)");
  }
  if (resolved < 0 || resolved >= n) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "face vertex index %d out of range (%d vertices defined so far)", value, n));
  }
  *index = static_cast<uint64_t>(resolved);
  return absl::OkStatus();
}

absl::Status ParseLine(std::string_view line, MeshBuilder* builder,
                       std::vector<uint64_t>* polygon) {
  std::string_view keyword;
  if (!NextToken(&line, &keyword) || keyword[0] == '#') return absl::OkStatus();
  if (keyword == "v") {
    double xyz[3];
    for (double& c : xyz) {
      std::string_view token;
      if (!NextToken(&line, &token)) {
        return absl::InvalidArgumentError("vertex needs 3 coordinates");
      }
      if (!ParseDouble(token, &c)) {
        return absl::InvalidArgumentError(
            absl::StrFormat("vertex coordinate %s is not a number", QuoteForError(token)));
      }
    }
    // Further values (w, or per-vertex colours) do not change the position.
    return builder->AddVertex(xyz[0], xyz[1], xyz[2]);
  }
  if (keyword == "f") {
    polygon->clear();
    std::string_view token;
    while (NextToken(&line, &token)) {
      if (token[0] == '#') break;
      // A polygon with more corners than the triangle budget is rejected
      // before its index list can grow with the line.
      if (polygon->size() >= builder->limits().max_triangles + 2) {
        return absl::ResourceExhaustedError(absl::StrFormat("a face has more than %d vertices",
                                                            builder->limits().max_triangles + 2));
      }
      uint64_t index = 0;
      if (absl::Status s = ParseFaceVertex(token, builder->vertex_count(), &index); !s.ok()) {
        return s;
      }
      polygon->push_back(index);
    }
    // Some exporters write loose edges as two-vertex faces (desk and
    // kitchenaid in the CC0 library): like `l`, they hold no surface.
    if (polygon->size() < 3) return absl::OkStatus();
    return builder->AddPolygon(*polygon);
  }
  // vt, vn, vp, l, p, o, g, s, mtllib, usemtl and free-form statements carry
  // no triangle geometry.
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<TriangleMesh> ReadObj(std::string_view bytes, const ImportLimits& limits) {
  MeshBuilder builder(limits);
  std::vector<uint64_t> polygon;
  LineReader reader(bytes);
  std::string_view line;
  while (reader.NextLine(&line)) {
    absl::Status status = ParseLine(line, &builder, &polygon);
    if (!status.ok()) {
      return WithContext(status, absl::StrFormat("OBJ line %d", reader.line_number()));
    }
  }
  absl::StatusOr<TriangleMesh> mesh = std::move(builder).Finish();
  if (!mesh.ok()) return WithContext(mesh.status(), "OBJ");
  return mesh;
}

}  // namespace samp::scene::internal
