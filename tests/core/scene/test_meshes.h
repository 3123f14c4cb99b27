// Tiny hand-built meshes and files for the core/scene tests.
#ifndef SAMP_TESTS_CORE_SCENE_TEST_MESHES_H_
#define SAMP_TESTS_CORE_SCENE_TEST_MESHES_H_

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/scene/mesh.h"

namespace samp::scene::testing {

// Normal of triangle `t` of `mesh` (not normalised).
inline Vec3 FaceNormal(const TriangleMesh& mesh, size_t t) {
  const auto& f = mesh.triangles[t];
  return (mesh.vertices[f[1]] - mesh.vertices[f[0]])
      .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
}

// An axis-aligned box with 8 shared corners and 12 triangles, all
// counter-clockwise seen from outside (scene::BoxMesh).
inline TriangleMesh Box(const Vec3& min, const Vec3& max) { return BoxMesh(min, max); }

// The 4-byte-aligned little-endian GLB container around `json` and `bin`
// (`bin` empty: no BIN chunk).
inline std::string MakeGlb(std::string json, std::string bin) {
  while (json.size() % 4 != 0) json.push_back(' ');
  while (bin.size() % 4 != 0) bin.push_back('\0');
  std::string out;
  auto u32 = [&out](uint32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);
    out.append(b, 4);
  };
  const uint32_t total =
      static_cast<uint32_t>(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size()));
  out.append("glTF", 4);
  u32(2);
  u32(total);
  u32(static_cast<uint32_t>(json.size()));
  u32(0x4E4F534A);
  out += json;
  if (!bin.empty()) {
    u32(static_cast<uint32_t>(bin.size()));
    u32(0x004E4942);
    out += bin;
  }
  return out;
}

// Appends the raw little-endian bytes of `values`.
template <typename T>
void AppendRaw(std::string* out, std::initializer_list<T> values) {
  for (T v : values) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out->append(b, sizeof(T));
  }
}

}  // namespace samp::scene::testing

#endif  // SAMP_TESTS_CORE_SCENE_TEST_MESHES_H_
