// libFuzzer target for the mesh importers: the first byte picks the format
// (MeshFormat, modulo 4), the rest is the file. Successful imports must
// satisfy ValidateMesh and go through RepairMesh, whose output must be
// valid too. Built by the `fuzz` preset:
//
//   cmake --preset fuzz && cmake --build build/fuzz --target mesh_import_fuzzer
//   mkdir -p /tmp/corpus && cp tests/fuzz/corpus/* /tmp/corpus/
//   build/fuzz/tests/fuzz/mesh_import_fuzzer -dict=tests/fuzz/mesh_import.dict \
//       -max_total_time=60 /tmp/corpus
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "core/scene/mesh.h"
#include "core/scene/mesh_import.h"
#include "core/scene/mesh_repair.h"

namespace {

void Fail(const char* what, const absl::Status& status) {
  std::fprintf(stderr, "%s: %s\n", what, status.ToString().c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace samp::scene;
  if (size < 1) return 0;
  const MeshFormat format = static_cast<MeshFormat>(data[0] % 4);
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  // Small limits keep each run fast; the code paths are those of the
  // defaults.
  ImportLimits limits;
  limits.max_file_bytes = 1 << 20;
  limits.max_vertices = 1 << 16;
  limits.max_triangles = 1 << 16;
  absl::StatusOr<TriangleMesh> mesh = ImportMeshFile(format, bytes, limits);
  if (!mesh.ok()) {
    const absl::StatusCode code = mesh.status().code();
    if (code != absl::StatusCode::kInvalidArgument &&
        code != absl::StatusCode::kResourceExhausted) {
      Fail("unexpected import error code", mesh.status());
    }
    return 0;
  }
  if (absl::Status s = ValidateMesh(*mesh); !s.ok()) Fail("import returned an invalid mesh", s);
  if (mesh->vertices.size() > limits.max_vertices ||
      mesh->triangles.size() > limits.max_triangles) {
    Fail("import exceeded its limits", absl::OkStatus());
  }
  const size_t input_triangles = mesh->triangles.size();
  absl::StatusOr<RepairedMesh> repaired = RepairMesh(*std::move(mesh));
  if (!repaired.ok()) {
    if (repaired.status().code() != absl::StatusCode::kInvalidArgument) {
      Fail("unexpected repair error code", repaired.status());
    }
    return 0;
  }
  if (absl::Status s = ValidateMesh(repaired->mesh); !s.ok())
    Fail("repair returned an invalid mesh", s);
  const RepairReport& r = repaired->report;
  if (r.input_triangles != input_triangles ||
      r.output_triangles + r.degenerate_faces + r.duplicate_faces != r.input_triangles ||
      r.output_triangles != repaired->mesh.triangles.size() ||
      r.flipped_faces > r.output_triangles) {
    Fail("inconsistent repair report", absl::OkStatus());
  }
  return 0;
}
