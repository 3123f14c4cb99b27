// A reader of Sweet Home 3D furniture libraries (.sh3f): a zip holding
// PluginFurnitureCatalog.properties and one OBJ model (+ MTL, textures) per
// piece. Used by the demo scene and, later, by the studio.
#ifndef SAMP_CORE_FURNITURE_CATALOG_H_
#define SAMP_CORE_FURNITURE_CATALOG_H_

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/scene/mesh.h"

namespace samp::furniture {

// The default location of Debian's CC0 library (package sweethome3d-furniture).
inline constexpr std::string_view kDefaultCc0Library =
    "/usr/share/sweethome3d/furniture/BlendSwap-CC-0.sh3f";

// One catalog entry, as the properties file describes it.
struct CatalogEntry {
  std::string id;        // e.g. "Blend Swap CC-0#sofa2"
  std::string name;      // e.g. "Sofa"
  std::string category;  // the catalog's own room category, e.g. "Living room"
  std::string tags;      // e.g. "Blend Swap, Seat"
  std::string model;     // path of the OBJ inside the zip, no leading '/'
  std::string creator;
  // Catalog size in metres: width (x), depth (z), height (y) of the model's
  // bounding box once rescaled.
  float width = 0, depth = 0, height = 0;
};

class Catalog {
 public:
  // Reads the zip's entry list and its PluginFurnitureCatalog.properties.
  // Errors: NotFound (no file), InvalidArgument (not a zip, no catalog, a
  // malformed entry: names the entry and key).
  static absl::StatusOr<std::unique_ptr<Catalog>> Open(const std::string& path);
  ~Catalog();

  const std::vector<CatalogEntry>& entries() const { return entries_; }
  // nullptr if absent. `short_id` is the part after '#', e.g. "sofa2".
  const CatalogEntry* Find(std::string_view short_id) const;

  // The raw bytes of a file inside the library (e.g. the entry's OBJ).
  absl::StatusOr<std::string> ReadFile(std::string_view path_in_zip) const;

  // The entry's model as a mesh in metres, Y-up, rescaled per axis so that its
  // bounding box is exactly width x height x depth, centred on x and z with
  // its lowest point at y = 0.
  absl::StatusOr<scene::TriangleMesh> LoadModel(const CatalogEntry& entry) const;

 private:
  Catalog() = default;
  std::string path_;
  std::vector<CatalogEntry> entries_;
};

}  // namespace samp::furniture

#endif  // SAMP_CORE_FURNITURE_CATALOG_H_
