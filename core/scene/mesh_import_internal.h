// Internal to samp_scene: the pieces the per-format readers share. Not part
// of the public contract.
#ifndef SAMP_CORE_SCENE_MESH_IMPORT_INTERNAL_H_
#define SAMP_CORE_SCENE_MESH_IMPORT_INTERNAL_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/scene/mesh.h"
#include "core/scene/mesh_import.h"

namespace samp::scene::internal {

// Splits text into lines ('\n'; a trailing '\r' is whitespace) and lines
// into whitespace-separated tokens, without copying.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  // False at the end of the text. Line numbers start at 1.
  bool NextLine(std::string_view* line);
  size_t line_number() const { return line_number_; }
  // Bytes consumed so far (the offset of the next line).
  size_t offset() const { return pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  size_t line_number_ = 0;
};

// Pops the next token of `line` (spaces, tabs, '\r', '\v', '\f' separate);
// false if none is left.
bool NextToken(std::string_view* line, std::string_view* token);

// Strict numeric parsing of a whole token (locale-independent; a leading
// '+' is allowed). False for trailing garbage or out-of-range values.
bool ParseDouble(std::string_view token, double* value);
bool ParseInt64(std::string_view token, int64_t* value);
bool ParseUint64(std::string_view token, uint64_t* value);

// `status` with "<context>: " in front of its message (OK stays OK).
absl::Status WithContext(const absl::Status& status, std::string_view context);

// Accumulates vertices and polygons while enforcing ImportLimits, so that a
// reader never holds more than the limits allow. Polygons are
// fan-triangulated around their first vertex. Messages carry no format or
// location: readers add them with WithContext.
class MeshBuilder {
 public:
  explicit MeshBuilder(const ImportLimits& limits) : limits_(limits) {}

  // Errors: InvalidArgument if a coordinate is not finite once converted to
  // float; ResourceExhausted past limits.max_vertices.
  absl::Status AddVertex(double x, double y, double z);
  // `indices` are 0-based and must be < vertex_count(). Errors:
  // InvalidArgument (fewer than 3 indices, index out of range),
  // ResourceExhausted past limits.max_triangles.
  absl::Status AddPolygon(absl::Span<const uint64_t> indices);
  // Checks the triangle budget before a reader allocates for `triangles`.
  absl::Status ReserveTriangles(uint64_t triangles);

  size_t vertex_count() const { return mesh_.vertices.size(); }
  size_t triangle_count() const { return mesh_.triangles.size(); }
  TriangleMesh& mesh() { return mesh_; }

  // Errors: InvalidArgument if there is no triangle.
  absl::StatusOr<TriangleMesh> Finish() &&;

  const ImportLimits& limits() const { return limits_; }

 private:
  ImportLimits limits_;
  TriangleMesh mesh_;
};

// One reader per format. `bytes` is already known to be within
// limits.max_file_bytes.
absl::StatusOr<TriangleMesh> ReadObj(std::string_view bytes, const ImportLimits& limits);
absl::StatusOr<TriangleMesh> ReadOff(std::string_view bytes, const ImportLimits& limits);
absl::StatusOr<TriangleMesh> ReadPly(std::string_view bytes, const ImportLimits& limits);
absl::StatusOr<TriangleMesh> ReadGlb(std::string_view bytes, const ImportLimits& limits);

// What the PLY header pre-check learnt; the caller hands the bytes to CGAL
// only after it passed.
struct PlySoup {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> polygons;
};
// CGAL::IO::read_PLY on `bytes` (mesh_io_cgal.cc, one of the two CGAL
// translation units). Never throws; false if CGAL reports failure.
bool ReadPlyWithCgal(std::string_view bytes, PlySoup* soup);

}  // namespace samp::scene::internal

#endif  // SAMP_CORE_SCENE_MESH_IMPORT_INTERNAL_H_
