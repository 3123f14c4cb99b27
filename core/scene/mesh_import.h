// ImportMesh: the first stage of the scene pipeline
//   ImportMesh -> RepairMesh -> BuildScene (voxelise, grids) -> BuildNavMesh.
//
// Importers parse untrusted bytes from clients: they never crash or hang on
// malformed input, they enforce the limits before allocating by them, and
// every error says what is wrong.
#ifndef SAMP_CORE_SCENE_MESH_IMPORT_H_
#define SAMP_CORE_SCENE_MESH_IMPORT_H_

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/scene/mesh.h"

namespace samp::scene {

enum class MeshFormat { kObj, kPly, kOff, kGlb };

struct ImportLimits {
  size_t max_file_bytes = 64u << 20;  // [Limit: > 0] bytes of one mesh file
  size_t max_triangles = 2'000'000;   // [Limit: > 0] triangles after triangulation
  size_t max_vertices = 4'000'000;    // [Limit: > 0]
  // A GLB's JSON chunk: its parser holds about 200 bytes per JSON value
  // (numbers, strings, keys, arrays, objects), so the values are counted
  // before it runs. Real models keep their geometry in the BIN chunk and
  // need a few thousand values; at these limits the worst JSON peaks at
  // about 50 MiB (tests/reliability/upload_memory_test.cc, docs/reliability.md).
  size_t max_glb_json_bytes = 4u << 20;  // [Limit: > 0]
  size_t max_glb_json_values = 250'000;  // [Limit: > 0]
};

// Parses a mesh file's bytes. Polygons are fan-triangulated; OBJ materials,
// normals and texture coordinates are ignored; every glTF mesh primitive of
// mode TRIANGLES in the default scene is included with its node transforms
// (other primitive modes are skipped; a glTF with no scene uses its root
// nodes). Coordinates are returned as in the file (see LocalFromFile).
// Accepted: OBJ (v/f, negative indices; faces of fewer than 3 vertices and
// all other statements are skipped as they hold no surface), ASCII OFF
// ([ST][C][N][4]OFF; binary OFF is rejected), PLY (ascii and both binary
// byte orders; list counts must be uchar or ushort, vertex indices int or
// uint), GLB version 2 (buffers only from the BIN chunk or data: URIs; no
// file access, images are not decoded).
// Errors: InvalidArgument (malformed bytes, non-finite coordinates, indices
// out of range, no triangles), ResourceExhausted (over `limits`, checked
// before allocating by any count the file declares). Thread-safe; never
// throws.
absl::StatusOr<TriangleMesh> ImportMeshFile(MeshFormat format, std::string_view bytes,
                                            const ImportLimits& limits);

// Builds a mesh from flat arrays: `positions` is x,y,z per vertex, `indices`
// three per triangle. Same errors as ImportMeshFile.
absl::StatusOr<TriangleMesh> ImportTriangleArrays(absl::Span<const float> positions,
                                                  absl::Span<const uint32_t> indices,
                                                  const ImportLimits& limits);

// How an object's mesh is placed in the scene: the mesh is first multiplied by
// `unit_scale`, then rotated from `up_axis` into Y-up, then scaled per axis by
// `scale`, then rotated and translated by `pose`.
struct MeshPlacement {
  float unit_scale = 1.0f;  // [Limit: > 0] e.g. 0.01 for cm
  geometry::UpAxis up_axis = geometry::UpAxis::kY;
  Vec3 scale = Vec3::Ones();  // [Limit: each > 0]
  geometry::Rigid pose = geometry::Rigid::Identity();
};

// Errors: InvalidArgument naming the field ("unit_scale", "scale.y", "pose")
// when a value is outside its limits or the pose is not a finite rigid
// transform.
absl::Status ValidatePlacement(const MeshPlacement& placement);

// The affine map from the mesh file's coordinates to object-local
// coordinates (unit scale, up axis, per-axis scale; no pose). Meaningful for
// placements that pass ValidatePlacement. A negative scale cannot occur
// there; mirrors given to Transformed directly keep faces outward.
Eigen::Affine3f LocalFromFile(const MeshPlacement& placement);

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_MESH_IMPORT_H_
