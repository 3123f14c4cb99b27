#include "core/scene/mesh_import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/scene/mesh_import_internal.h"

namespace samp::scene {
namespace internal {

bool LineReader::NextLine(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  *line = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  ++line_number_;
  return true;
}

namespace {
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
std::string_view StripPlus(std::string_view token) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  return token;
}
}  // namespace

bool NextToken(std::string_view* line, std::string_view* token) {
  size_t begin = 0;
  while (begin < line->size() && IsSpace((*line)[begin])) ++begin;
  if (begin == line->size()) {
    *line = {};
    return false;
  }
  size_t end = begin;
  while (end < line->size() && !IsSpace((*line)[end])) ++end;
  *token = line->substr(begin, end - begin);
  line->remove_prefix(end);
  return true;
}

bool ParseDouble(std::string_view token, double* value) {
  token = StripPlus(token);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

bool ParseInt64(std::string_view token, int64_t* value) {
  token = StripPlus(token);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

bool ParseUint64(std::string_view token, uint64_t* value) {
  token = StripPlus(token);
  if (token.empty() || token[0] == '-') return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

absl::Status WithContext(const absl::Status& status, std::string_view context) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrFormat("%s: %s", context, status.message()));
}

absl::Status MeshBuilder::AddVertex(double x, double y, double z) {
  // Converting a finite double beyond the float range is undefined
  // behaviour, so the range is checked before the cast.
  constexpr double kMax = std::numeric_limits<float>::max();
  for (double c : {x, y, z}) {
    if (!std::isfinite(c) || std::fabs(c) > kMax) {
      return absl::InvalidArgumentError(
          absl::StrFormat("vertex %d has a non-finite coordinate (%g)", mesh_.vertices.size(), c));
    }
  }
  if (mesh_.vertices.size() >= limits_.max_vertices) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("more than %d vertices", limits_.max_vertices));
  }
  mesh_.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return absl::OkStatus();
}

absl::Status MeshBuilder::ReserveTriangles(uint64_t triangles) {
  if (triangles > limits_.max_triangles - std::min(limits_.max_triangles, triangle_count())) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("more than %d triangles", limits_.max_triangles));
  }
  mesh_.triangles.reserve(triangle_count() + triangles);
  return absl::OkStatus();
}

absl::Status MeshBuilder::AddPolygon(absl::Span<const uint64_t> indices) {
  if (indices.size() < 3) {
    return absl::InvalidArgumentError(
        absl::StrFormat("a polygon has %d vertices, at least 3 needed", indices.size()));
  }
  const size_t n = mesh_.vertices.size();
  for (uint64_t index : indices) {
    if (index >= n) {
      return absl::InvalidArgumentError(
          absl::StrFormat("vertex index %d out of range (%d vertices)", index, n));
    }
  }
  const size_t added = indices.size() - 2;
  if (added > limits_.max_triangles - std::min(limits_.max_triangles, triangle_count())) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("more than %d triangles", limits_.max_triangles));
  }
  for (size_t i = 1; i + 1 < indices.size(); ++i) {
    mesh_.triangles.push_back({static_cast<uint32_t>(indices[0]), static_cast<uint32_t>(indices[i]),
                               static_cast<uint32_t>(indices[i + 1])});
  }
  return absl::OkStatus();
}

absl::StatusOr<TriangleMesh> MeshBuilder::Finish() && {
  if (mesh_.triangles.empty()) {
    return absl::InvalidArgumentError("the file contains no triangles");
  }
  return std::move(mesh_);
}

}  // namespace internal

absl::StatusOr<TriangleMesh> ImportMeshFile(MeshFormat format, std::string_view bytes,
                                            const ImportLimits& limits) {
  if (bytes.size() > limits.max_file_bytes) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("mesh file of %d bytes exceeds the limit of %d bytes", bytes.size(),
                        limits.max_file_bytes));
  }
  switch (format) {
    case MeshFormat::kObj:
      return internal::ReadObj(bytes, limits);
    case MeshFormat::kPly:
      return internal::ReadPly(bytes, limits);
    case MeshFormat::kOff:
      return internal::ReadOff(bytes, limits);
    case MeshFormat::kGlb:
      return internal::ReadGlb(bytes, limits);
  }
  return absl::InvalidArgumentError("unknown mesh format");
}

absl::StatusOr<TriangleMesh> ImportTriangleArrays(absl::Span<const float> positions,
                                                  absl::Span<const uint32_t> indices,
                                                  const ImportLimits& limits) {
  if (positions.size() % 3 != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "positions has %d floats, not a multiple of 3 (x, y, z per vertex)", positions.size()));
  }
  if (indices.size() % 3 != 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "indices has %d entries, not a multiple of 3 (one triple per triangle)", indices.size()));
  }
  const size_t vertex_count = positions.size() / 3;
  const size_t triangle_count = indices.size() / 3;
  if (vertex_count > limits.max_vertices) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "positions holds %d vertices, over the limit of %d", vertex_count, limits.max_vertices));
  }
  if (triangle_count > limits.max_triangles) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "indices holds %d triangles, over the limit of %d", triangle_count, limits.max_triangles));
  }
  if (triangle_count == 0) return absl::InvalidArgumentError("indices is empty: no triangles");
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!std::isfinite(positions[i])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("positions[%d] is not finite (%g)", i, positions[i]));
    }
  }
  for (size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] >= vertex_count) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "indices[%d] = %d is out of range (%d vertices)", i, indices[i], vertex_count));
    }
  }
  TriangleMesh mesh;
  mesh.vertices.reserve(vertex_count);
  for (size_t i = 0; i < vertex_count; ++i) {
    mesh.vertices.emplace_back(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
  }
  mesh.triangles.reserve(triangle_count);
  for (size_t i = 0; i < triangle_count; ++i) {
    mesh.triangles.push_back({indices[3 * i], indices[3 * i + 1], indices[3 * i + 2]});
  }
  return mesh;
}

absl::Status ValidatePlacement(const MeshPlacement& placement) {
  if (!(std::isfinite(placement.unit_scale) && placement.unit_scale > 0.0f)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("unit_scale must be finite and > 0, got %g", placement.unit_scale));
  }
  for (int axis = 0; axis < 3; ++axis) {
    const float s = placement.scale[axis];
    if (!(std::isfinite(s) && s > 0.0f)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("scale.%c must be finite and > 0, got %g", "xyz"[axis], s));
    }
  }
  if (placement.up_axis != geometry::UpAxis::kY && placement.up_axis != geometry::UpAxis::kZ) {
    return absl::InvalidArgumentError("up_axis is not Y or Z");
  }
  const Eigen::Matrix4f& m = placement.pose.matrix();
  if (!m.allFinite()) return absl::InvalidArgumentError("pose has a non-finite entry");
  const Eigen::Matrix3f r = placement.pose.linear();
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3f::Identity(), 1e-3f) || r.determinant() < 0.0f) {
    return absl::InvalidArgumentError("pose is not a rotation plus translation");
  }
  return absl::OkStatus();
}

Eigen::Affine3f LocalFromFile(const MeshPlacement& placement) {
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.linear() =
      placement.scale.asDiagonal() * geometry::ToYUp(placement.up_axis) * placement.unit_scale;
  return t;
}

}  // namespace samp::scene
