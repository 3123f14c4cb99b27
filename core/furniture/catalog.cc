#include "core/furniture/catalog.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/scene/mesh_import.h"

namespace samp::furniture {

Catalog::~Catalog() = default;

absl::StatusOr<std::unique_ptr<Catalog>> Catalog::Open(const std::string& path,
                                                       const CatalogLimits& limits) {
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<const ZipArchive> zip, ZipArchive::Open(path, limits.zip));
  if (!zip->Contains(kCatalogFileName)) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", path, "' is not a furniture library: it has no ", kCatalogFileName));
  }
  if (zip->DeclaredSize(kCatalogFileName) > limits.properties.max_bytes) {
    return absl::ResourceExhaustedError(
        absl::StrFormat("'%s': %s has %d bytes, more than the limit of %d", path, kCatalogFileName,
                        zip->DeclaredSize(kCatalogFileName), limits.properties.max_bytes));
  }
  SAMP_ASSIGN_OR_RETURN(std::string text, zip->ReadFile(kCatalogFileName));
  absl::StatusOr<std::vector<CatalogEntry>> entries = ParseCatalog(text, limits);
  if (!entries.ok()) {
    return absl::Status(entries.status().code(), absl::StrCat("'", path, "' ", kCatalogFileName,
                                                              ": ", entries.status().message()));
  }
  for (const CatalogEntry& entry : *entries) {
    if (!zip->Contains(entry.model)) {
      return absl::InvalidArgumentError(
          absl::StrFormat("'%s': entry %d ('%s'): model#%d '%s' is not in the library", path,
                          entry.index, entry.id, entry.index, entry.model));
    }
  }
  auto catalog = std::unique_ptr<Catalog>(new Catalog());
  catalog->zip_ = std::move(zip);
  catalog->limits_ = limits;
  catalog->entries_ = *std::move(entries);
  return catalog;
}

const CatalogEntry* Catalog::Find(std::string_view short_id) const {
  for (const CatalogEntry& entry : entries_) {
    if (entry.short_id == short_id) return &entry;
  }
  return nullptr;
}

absl::StatusOr<std::string> Catalog::ReadFile(std::string_view path_in_zip) const {
  return zip_->ReadFile(path_in_zip);
}

namespace {

// Vertices that no triangle uses would still count in the bounds, and so
// distort the rescale: bed3's OBJ keeps ~80 stray vertices 3 m from the bed,
// which squashed it to half its depth. Keeps the used ones in their order.
scene::TriangleMesh DropUnusedVertices(scene::TriangleMesh mesh) {
  constexpr uint32_t kUnused = ~uint32_t{0};
  std::vector<uint32_t> remap(mesh.vertices.size(), kUnused);
  for (const std::array<uint32_t, 3>& triangle : mesh.triangles) {
    for (uint32_t index : triangle) remap[index] = 0;
  }
  uint32_t kept = 0;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (remap[i] == kUnused) continue;
    remap[i] = kept;
    mesh.vertices[kept++] = mesh.vertices[i];
  }
  mesh.vertices.resize(kept);
  for (std::array<uint32_t, 3>& triangle : mesh.triangles) {
    for (uint32_t& index : triangle) index = remap[index];
  }
  return mesh;
}

}  // namespace

absl::StatusOr<scene::TriangleMesh> Catalog::LoadModel(const CatalogEntry& entry) const {
  auto context = [&](const absl::Status& status) {
    return absl::Status(status.code(), absl::StrFormat("model of entry %d ('%s'): %s", entry.index,
                                                       entry.id, status.message()));
  };
  absl::StatusOr<std::string> bytes = ReadFile(entry.model);
  if (!bytes.ok()) return context(bytes.status());
  scene::ImportLimits import_limits;
  import_limits.max_file_bytes = limits_.zip.max_file_bytes;
  import_limits.max_triangles = limits_.max_model_triangles;
  import_limits.max_vertices = limits_.max_model_vertices;
  absl::StatusOr<scene::TriangleMesh> imported =
      scene::ImportMeshFile(scene::MeshFormat::kObj, *bytes, import_limits);
  if (!imported.ok()) return context(imported.status());
  scene::TriangleMesh mesh = DropUnusedVertices(*std::move(imported));
  if (!entry.model_rotation.isIdentity()) {
    Eigen::Affine3f rotation = Eigen::Affine3f::Identity();
    rotation.linear() = entry.model_rotation;
    mesh = scene::Transformed(mesh, rotation);
  }

  const geometry::Aabb bounds = mesh.Bounds();
  const geometry::Vec3 size = bounds.Size();
  const geometry::Vec3 target(entry.width, entry.height, entry.depth);
  // A model much thinner than float precision on one axis cannot be
  // stretched to a size without amplifying noise.
  const float extent = size.maxCoeff();
  for (int axis = 0; axis < 3; ++axis) {
    if (!(size[axis] > 1e-6f * extent) || !std::isfinite(size[axis])) {
      return context(absl::InvalidArgumentError(absl::StrFormat(
          "the mesh is flat along %c (extent %g), it cannot be scaled to the catalog size",
          "xyz"[axis], size[axis])));
    }
  }
  const geometry::Vec3 scale = target.cwiseQuotient(size);
  const geometry::Vec3 anchor(bounds.Centre().x(), bounds.min.y(), bounds.Centre().z());
  for (geometry::Vec3& v : mesh.vertices) v = (v - anchor).cwiseProduct(scale);
  return mesh;
}

}  // namespace samp::furniture
