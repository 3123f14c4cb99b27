// A reader of Sweet Home 3D furniture libraries (.sh3f): a zip holding
// PluginFurnitureCatalog.properties and one OBJ model (+ MTL, textures) per
// piece. Used by the demo scene and, later, by the studio.
#ifndef SAMP_CORE_FURNITURE_CATALOG_H_
#define SAMP_CORE_FURNITURE_CATALOG_H_

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/furniture/properties.h"
#include "core/furniture/zip_archive.h"
#include "core/geometry/geometry.h"
#include "core/scene/mesh.h"

namespace samp::furniture {

// The default location of Debian's CC0 library (package sweethome3d-furniture).
inline constexpr std::string_view kDefaultCc0Library =
    "/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f";

// The catalog file inside a library.
inline constexpr char kCatalogFileName[] = "PluginFurnitureCatalog.properties";

// One catalog entry, as the properties file describes it.
struct CatalogEntry {
  int index = 0;         // the N of the properties keys "id#N", "name#N", ...
  std::string id;        // e.g. "Blend Swap CC-0#sofa2"
  std::string short_id;  // the part of `id` after its last '#', e.g. "sofa2"
  std::string name;      // e.g. "Sofa"
  std::string category;  // the catalog's own room category, e.g. "Living room"
  std::string tags;      // e.g. "Blend Swap, Seat"; "" if absent
  std::string model;     // path of the OBJ inside the zip, no leading '/'
  std::string creator;   // "" if absent
  // Catalog size in metres: width (x), depth (z), height (y) of the model's
  // bounding box once rotated by `model_rotation` and rescaled.
  float width = 0, depth = 0, height = 0;
  // Sweet Home 3D's optional modelRotation: a 3x3 matrix (row-major in the
  // file) applied to the model's vertices before rescaling, for models not
  // authored Y-up / facing +Z. Identity when absent.
  Eigen::Matrix3f model_rotation = Eigen::Matrix3f::Identity();
};

struct CatalogLimits {
  ZipLimits zip;  // max_file_bytes also bounds the OBJ
  PropertiesLimits properties;
  size_t max_entries = 10'000;             // [Limit: > 0] catalog entries
  size_t max_model_triangles = 2'000'000;  // [Limit: > 0] per model
  size_t max_model_vertices = 4'000'000;   // [Limit: > 0] per model
  // Sizes beyond this are taken for errors in the catalog. [Units: m]
  float max_size = 100.0f;
};

// Builds the entries from the text of a PluginFurnitureCatalog.properties.
// Every index N used by a key "<field>#N" is one entry; keys without an index
// describe the library and are ignored, as are fields this reader does not
// use (icon, creationDate, ...). Required per entry: id, name, category,
// model, width, depth, height (positive centimetres, at most
// `limits.max_size`); optional: tags, creator, modelRotation (9 finite
// numbers, invertible). Entries come back sorted by index.
// Errors: InvalidArgument naming the entry and key ("entry 12
// ('Blend Swap CC-0#x'): width#12 ..."), also for duplicate short ids and
// unsafe model paths (empty, "..", backslashes, URLs); errors of
// ParseProperties; ResourceExhausted over `limits.max_entries`.
absl::StatusOr<std::vector<CatalogEntry>> ParseCatalog(std::string_view properties_text,
                                                       const CatalogLimits& limits = {});

// A library opened for reading. Immutable; all methods are thread-safe.
class Catalog {
 public:
  // Reads the zip's entry list and its PluginFurnitureCatalog.properties, and
  // checks that every entry's model is in the zip.
  // Errors: NotFound (no file), InvalidArgument (not a zip, no catalog, a
  // malformed entry: names the entry and key; a model missing from the zip),
  // ResourceExhausted (over `limits`).
  static absl::StatusOr<std::unique_ptr<Catalog>> Open(const std::string& path,
                                                       const CatalogLimits& limits = {});
  ~Catalog();

  const std::vector<CatalogEntry>& entries() const { return entries_; }
  // nullptr if absent. `short_id` is the part after '#', e.g. "sofa2".
  const CatalogEntry* Find(std::string_view short_id) const;

  // The raw bytes of a file inside the library (e.g. the entry's OBJ), at
  // most `limits.zip.max_file_bytes`. Errors as ZipArchive::ReadFile.
  absl::StatusOr<std::string> ReadFile(std::string_view path_in_zip) const;

  // The entry's model as a mesh in metres, Y-up, rotated by the entry's
  // model_rotation and rescaled per axis so that its bounding box is exactly
  // width x height x depth, centred on x and z with its lowest point at y = 0.
  // Errors: those of ReadFile and scene::ImportMeshFile; InvalidArgument if
  // the model is flat along an axis (it cannot be stretched to the size).
  absl::StatusOr<scene::TriangleMesh> LoadModel(const CatalogEntry& entry) const;

 private:
  Catalog() = default;
  std::unique_ptr<const ZipArchive> zip_;
  CatalogLimits limits_;
  std::vector<CatalogEntry> entries_;
};

}  // namespace samp::furniture

#endif  // SAMP_CORE_FURNITURE_CATALOG_H_
