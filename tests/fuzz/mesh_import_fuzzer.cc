// libFuzzer target for the mesh importers: the first byte picks the format
// (MeshFormat, modulo 4), the rest is the file. Successful imports must
// satisfy ValidateMesh and go through RepairMesh, whose output must be
// valid too. No input may make the importer hold more than
// kMaxBytesPerInputByte per input byte beyond kFixedAllowance at its peak
// (counted by replacing operator new and delete): a file must not
// declare its way into memory it does not carry (a GLB's JSON tree, an
// accessor's count, a PLY's element count). Built by the `fuzz` preset:
//
//   cmake --preset fuzz && cmake --build build/fuzz --target mesh_import_fuzzer
//   mkdir -p /tmp/corpus && cp tests/fuzz/corpus/* /tmp/corpus/
//   build/fuzz/tests/fuzz/mesh_import_fuzzer -dict=tests/fuzz/mesh_import.dict \
//       -max_total_time=60 /tmp/corpus
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string_view>

#include "core/scene/mesh.h"
#include "core/scene/mesh_import.h"
#include "core/scene/mesh_repair.h"

namespace {

// Live bytes allocated through operator new, and their peak since the last
// reset (usable sizes: what the allocator really holds).
std::atomic<size_t> g_live{0};
std::atomic<size_t> g_peak{0};

void* Allocate(size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  const size_t live = g_live.fetch_add(malloc_usable_size(p)) + malloc_usable_size(p);
  size_t peak = g_peak.load();
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return p;
}

void Release(void* p) {
  if (p == nullptr) return;
  g_live.fetch_sub(malloc_usable_size(p));
  std::free(p);
}

// Mesh data costs a few bytes per input byte (a fan-triangulated OBJ face
// about 12, with the vectors' growth). A GLB's JSON costs about 200 bytes
// of parser memory per value, up to 100 per input byte, so the JSON values
// are held to kJsonValues here: a JSON of small values beyond that bound
// fails the check (a 4 KiB input of 2,000 zeros holds about 400 KiB).
constexpr size_t kMaxBytesPerInputByte = 32;
constexpr size_t kFixedAllowance = 128 << 10;
constexpr size_t kJsonValues = 64;

void Fail(const char* what, const absl::Status& status) {
  std::fprintf(stderr, "%s: %s\n", what, status.ToString().c_str());
  std::abort();
}

}  // namespace

void* operator new(size_t n) { return Allocate(n); }
void* operator new[](size_t n) { return Allocate(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  try {
    return Allocate(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](size_t n, const std::nothrow_t& tag) noexcept { return operator new(n, tag); }
void operator delete(void* p) noexcept { Release(p); }
void operator delete[](void* p) noexcept { Release(p); }
void operator delete(void* p, size_t) noexcept { Release(p); }
void operator delete[](void* p, size_t) noexcept { Release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { Release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { Release(p); }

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
  limits.max_glb_json_values = kJsonValues;
  const size_t before = g_live.load();
  g_peak.store(before);
  absl::StatusOr<TriangleMesh> mesh = ImportMeshFile(format, bytes, limits);
  const size_t held = g_peak.load() - before;
  if (held > kFixedAllowance + kMaxBytesPerInputByte * size) {
    std::fprintf(stderr, "the import of %zu bytes held %zu bytes at its peak\n", size, held);
    std::abort();
  }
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
